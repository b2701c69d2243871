#pragma once
// The fuzzed entry points: each takes the bytes of one user file and must return normally or throw
// core::InvalidInput (bad input, exit 2). Anything else, an other exception, a crash, a sanitizer report or a
// hang, is a bug. Shared by the libFuzzer programs and the regression test that replays tests/fuzz/.

#include <string_view>

namespace helicam::fuzz {

/// A job file: parse and validate it (machines named by its operations come from postprocessors/).
void job_file(std::string_view bytes);
/// A machine file: parse it; when valid, post a short fixed toolpath for it.
void machine_file(std::string_view bytes);
/// A toolpath file: parse it; when valid and short, post it for the shipped 4-axis and trunnion machines.
void toolpath_file(std::string_view bytes);

}  // namespace helicam::fuzz
