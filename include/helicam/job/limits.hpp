#pragma once
/// \file Resource bounds of a job, table [limits] of the job file: an operation whose toolpath or program would
/// grow past one stops with an error (exit 2) that names the key, before it exhausts memory. Never clamped:
/// raising a limit is the user's decision.

#include <cstddef>
#include <map>
#include <string>

#include "helicam/core/error.hpp"
#include "helicam/post/gcode.hpp"
#include "helicam/post/program.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/toolpath/plan.hpp"
#include "helicam/toolpath/tool.hpp"

namespace helicam::job {

struct Limits {
  std::size_t max_poses = toolpath::PlanOptions{}.max_poses;     ///< poses of one operation's toolpath, >= 1
  std::size_t max_blocks = post::ProgramOptions{}.max_blocks;    ///< motion blocks of one operation's program, >= 1
  std::size_t max_gcode_bytes = post::GcodeOptions{}.max_bytes;  ///< bytes of one operation's G-code file, >= 1
  std::string source;                ///< the job file the limits come from (empty: built in code)
  std::map<std::string, int> lines;  ///< line of "limits" and of each key given ("limits.max_poses")
};

/// The error for limit `key` ("max_poses", "max_blocks", "max_gcode_bytes") of `limits`, which the operation
/// `operation` would exceed: located at the key in the job file, or at the file when the default applies.
core::Diagnostic limit_exceeded(const Limits& limits, const std::string& key, const std::string& operation,
                                const std::string& message);

/// Whether the error is a limit of [limits] being exceeded (its first diagnostic's key is "limits.<key>").
bool exceeds_limits(const core::InvalidInput& error);

/// toolpath::plan_finishing with options.max_poses = limits.max_poses. Throws core::InvalidInput (limits.max_poses)
/// when the path would hold more poses; every other problem stays in the result, as plan_finishing reports it.
toolpath::PlanResult plan_within(const Limits& limits, const std::string& operation, const surface::PartFaces& part,
                                 const toolpath::Tool& tool, toolpath::PlanOptions options);

}  // namespace helicam::job
