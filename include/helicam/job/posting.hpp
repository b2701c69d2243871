#pragma once
/// \file From a toolpath to a G-code program for one machine: the machine file looked up by name, the
/// canonical moves, the machine program, the text. Shared by `helicam run` and `helicam post`.

#include <filesystem>
#include <string>
#include <vector>

#include "helicam/job/limits.hpp"
#include "helicam/post/cycle_time.hpp"
#include "helicam/job/toolpath_csv.hpp"
#include "helicam/post/gcode.hpp"
#include "helicam/post/machine.hpp"
#include "helicam/post/program.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::job {

/// A machine by name (postprocessors_dir()/<name>.toml) or, for a name ending in ".toml", the file relative
/// to `base_dir`. Throws core::IoError when there is no such file, core::InvalidInput for a malformed one.
post::Machine load_machine(const std::string& name_or_file, const std::filesystem::path& base_dir);

struct PostSettings {
  double feed_mm_per_min = 600.0;   ///< cutting feed [mm/min], > 0 (links and plunges: post::MoveSettings)
  double spindle_rpm = 10000.0;     ///< spindle speed [1/min], > 0
  int tool_number = 1;              ///< T and H number, >= 1
  std::string tool_name;            ///< for comments
  double tip_tolerance_mm = 0.001;  ///< tool-tip deviation allowed where the post linearizes [mm], > 0
  double path_tolerance_mm = 0.0005; ///< deviation the controller's blending may add (path-mode words) [mm], > 0
  double tool_length_mm = 0.0;      ///< ball tip to the holder's top, for machines with tool_length = "post" [mm]
  Limits limits;                    ///< max_blocks and max_gcode_bytes bound the program (max_poses is the planner's)
  std::string operation;            ///< the operation posted, for a limit's error
};

struct Operation;
struct Job;

/// Where an operation's path came from and how it is posted: what its toolpath file carries, so that
/// `helicam post` of that file makes the same program as `helicam run`.
ToolpathOrigin origin_of(const Job& job, const Operation& op);

struct Posted {
  post::MoveList moves;            ///< the canonical moves the program was built from (MotionBlock::move indexes them)
  post::MachineProgram program;
  std::string gcode;
  post::CycleTime cycle_time;  ///< the estimate stated in the program header
  std::vector<std::size_t> motion_items;  ///< the program item of every motion line of gcode, in order
};

/// The settings a toolpath's origin gives (`helicam run` writes them into the toolpath file): its feed, spindle,
/// tool number, tolerance and tool length, the defaults for what it does not say.
PostSettings post_settings(const ToolpathOrigin& origin);
/// The program header of a toolpath's origin, as `helicam run` writes it and `helicam post` reproduces it. Its tool
/// line is origin.tool_text, else the tool's name, shape and radius: "ball3 (ball R 3 mm)", "(bull R 3 mm, corner r
/// 0.5 mm)" (a ball without origin.tool_shape).
post::ProgramHeader program_header(const ToolpathOrigin& origin, double ball_radius_mm, const std::string& version);

/// Posts a toolpath. Throws core::InvalidInput for a pose the machine cannot reach (naming pose and axis) and
/// core::LimitExceeded for a program beyond settings.limits (naming the [limits] key).
Posted post_toolpath(const toolpath::Toolpath& path, const post::Machine& machine, const PostSettings& settings,
                     const post::ProgramHeader& header);

}  // namespace helicam::job
