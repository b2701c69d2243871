#include "helicam/job/posting.hpp"

#include <fmt/format.h>

#include "helicam/surface/part_faces.hpp"
#include "helicam/job/job_file.hpp"
#include "helicam/post/gcode_check.hpp"
#include "helicam/post/moves.hpp"

namespace helicam::job {

post::Machine load_machine(const std::string& name_or_file, const std::filesystem::path& base_dir) {
  const bool is_file = name_or_file.size() > 5 && name_or_file.substr(name_or_file.size() - 5) == ".toml";
  return post::read_machine(is_file ? base_dir / name_or_file : post::machine_file(postprocessors_dir(), name_or_file));
}

ToolpathOrigin origin_of(const Job& job, const Operation& op) {
  ToolpathOrigin o;
  o.operation = op.name;
  o.part = surface::part_name(op.part);
  o.tool = op.tool;
  o.job = job.source;
  o.feed_mm_per_min = op.feed_mm_per_min;
  o.rapid_mm_per_min = op.rapid_mm_per_min;
  o.spindle_rpm = op.spindle_rpm;
  o.tool_number = op.tool_number;
  o.post_tolerance_mm = op.post_tolerance_mm;
  o.path_tolerance_mm = op.path_tolerance_mm.value_or(kDefaultTrajectoryShare * op.check.gouge_tolerance_mm);
  o.tolerances = op.kind == OperationKind::Rough
                     ? fmt::format("stock to leave {} mm, stepdown {} mm, chord {} mm, gouge {} mm, post tip {} mm, "
                                   "path {} mm",
                                   op.rough.stock_to_leave_mm, op.rough.stepdown_mm, op.rough.chord_tolerance_mm,
                                   op.check.gouge_tolerance_mm, op.post_tolerance_mm, *o.path_tolerance_mm)
                     : fmt::format("{}scallop {} mm, chord {} mm, gouge {} mm, post tip {} mm, path {} mm",
                                   op.kind == OperationKind::SemiFinish
                                       ? fmt::format("stock to leave {} mm, ", op.check.stock_to_leave_mm)
                                       : std::string(),
                                   op.plan.scallop_mm, op.plan.chord_tolerance_mm, op.check.gouge_tolerance_mm,
                                   op.post_tolerance_mm, *o.path_tolerance_mm);
  o.tool_shape = job.tool_of(op);
  return o;
}

PostSettings post_settings(const ToolpathOrigin& origin) {
  PostSettings s;
  s.feed_mm_per_min = origin.feed_mm_per_min.value_or(s.feed_mm_per_min);
  s.spindle_rpm = origin.spindle_rpm.value_or(s.spindle_rpm);
  s.tool_number = origin.tool_number.value_or(s.tool_number);
  s.tip_tolerance_mm = origin.post_tolerance_mm.value_or(s.tip_tolerance_mm);
  s.path_tolerance_mm = origin.path_tolerance_mm.value_or(s.path_tolerance_mm);
  if (origin.tool_shape) s.tool_length_mm = toolpath::overall_length_mm(*origin.tool_shape);
  s.tool_name = origin.tool;
  s.operation = origin.operation;
  return s;
}

post::ProgramHeader program_header(const ToolpathOrigin& origin, double ball_radius_mm, const std::string& version) {
  post::ProgramHeader header;
  header.program = origin.operation.empty() ? "helicam" : origin.operation;
  header.job = origin.job;
  header.operation = origin.operation;
  header.part = origin.header_part.empty() ? origin.part : origin.header_part;
  header.setup = origin.setup;
  const toolpath::ToolShape shape = origin.tool_shape ? origin.tool_shape->shape : toolpath::ToolShape::Ball;
  const std::string corner = shape == toolpath::ToolShape::Bull
                                 ? fmt::format(", corner r {} mm", origin.tool_shape->corner_radius_mm)
                                 : std::string();
  header.tool = origin.tool_text.empty()
                    ? fmt::format("{} ({} R {} mm{})", origin.tool, toolpath::shape_name(shape), ball_radius_mm, corner)
                    : origin.tool_text;
  header.stock = origin.stock;
  header.tool_list = origin.tool_list;
  header.tolerances = origin.tolerances.empty()
                          ? fmt::format("post tip {} mm", origin.post_tolerance_mm.value_or(PostSettings{}.tip_tolerance_mm))
                          : origin.tolerances;
  header.version = version;
  return header;
}

Posted post_toolpath(const toolpath::Toolpath& path, const post::Machine& machine, const PostSettings& s,
                     const post::ProgramHeader& header) {
  post::MoveSettings settings;
  settings.feed_mm_per_min = s.feed_mm_per_min;  // links and plunges by MoveSettings' feed policy
  settings.spindle_rpm = s.spindle_rpm;
  settings.tool_number = s.tool_number;
  settings.tool_name = s.tool_name;
  settings.tool_length_mm = s.tool_length_mm;
  post::ProgramOptions options;
  options.tip_tolerance_mm = s.tip_tolerance_mm;
  options.tool_length_mm = s.tool_length_mm;
  options.max_blocks = s.limits.max_blocks;
  post::GcodeOptions gcode;
  gcode.max_bytes = s.limits.max_gcode_bytes;
  gcode.path_tolerance_mm = s.path_tolerance_mm;
  Posted out;
  try {
    out.moves = post::to_moves(path, settings);
    out.program = post::make_program(out.moves, machine, options);
    post::CycleTimeOptions timing;
    timing.path_tolerance_mm = s.path_tolerance_mm;
    out.cycle_time = post::estimate_cycle_time(out.program, machine, timing);
    post::ProgramHeader stated = header;
    stated.cycle_time_s = out.cycle_time.total_s;
    post::Gcode text = post::emit_gcode(out.program, machine, stated, gcode);
    out.gcode = std::move(text.text);
    out.motion_items = std::move(text.motion_items);
    post::check_gcode(out.gcode, machine);  // no program its controller refuses is ever published
  } catch (const core::LimitExceeded& e) {
    throw limit_exceeded(s.limits, e.limit(), s.operation.empty() ? header.program : s.operation,
                         e.diagnostics().front().message);
  }
  return out;
}

}  // namespace helicam::job
