#pragma once
/// \file From a toolpath to a G-code program for one machine: the machine file looked up by name, the
/// canonical moves, the machine program, the text. Shared by `helicam run` and `helicam post`.

#include <filesystem>
#include <string>

#include "helicam/job/limits.hpp"
#include "helicam/post/gcode.hpp"
#include "helicam/post/machine.hpp"
#include "helicam/post/program.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::job {

/// A machine by name (postprocessors_dir()/<name>.toml) or, for a name ending in ".toml", the file relative
/// to `base_dir`. Throws core::IoError when there is no such file, core::InvalidInput for a malformed one.
post::Machine load_machine(const std::string& name_or_file, const std::filesystem::path& base_dir);

struct PostSettings {
  double feed_mm_per_min = 600.0;   ///< cutting feed [mm/min], > 0 (links at the same feed, plunges at half)
  double spindle_rpm = 10000.0;     ///< spindle speed [1/min], > 0
  int tool_number = 1;              ///< T and H number, >= 1
  std::string tool_name;            ///< for comments
  double tip_tolerance_mm = 0.001;  ///< tool-tip deviation allowed where the post linearizes [mm], > 0
  Limits limits;                    ///< max_blocks and max_gcode_bytes bound the program (max_poses is the planner's)
  std::string operation;            ///< the operation posted, for a limit's error
};

struct Posted {
  post::MachineProgram program;
  std::string gcode;
};

/// Posts a toolpath. Throws core::InvalidInput for a pose the machine cannot reach (naming pose and axis) and
/// for a program beyond settings.limits (naming the [limits] key).
Posted post_toolpath(const toolpath::Toolpath& path, const post::Machine& machine, const PostSettings& settings,
                     const post::ProgramHeader& header);

}  // namespace helicam::job
