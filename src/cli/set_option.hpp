#pragma once
// The --set KEY=VALUE option the commands that read a job file share.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "helicam/job/job_file.hpp"

namespace helicam::cli {

/// Adds --set (repeatable) to `cmd`, filling `values`.
inline void add_set_option(CLI::App* cmd, std::vector<std::string>& values) {
  cmd->add_option("--set", values,
                  "KEY=VALUE: replace a job-file key, e.g. design.lambda=0.65, parts.cam_base_mm=12, "
                  "tool.ball3.radius_mm=2.5, operation.cam_finish.scallop_mm=0.001 (repeatable)")
      ->allow_extra_args(false);  // one value per --set: a job file after it stays a job file
}

/// The overrides the --set values give. Throws core::InvalidInput for one that is not KEY=VALUE.
inline std::vector<job::KeyOverride> set_overrides(const std::vector<std::string>& values) {
  std::vector<job::KeyOverride> overrides;
  for (const std::string& s : values) overrides.push_back(job::parse_override(s, "--set"));
  return overrides;
}

}  // namespace helicam::cli
