#include "helicam/job/posting.hpp"

#include "helicam/job/job_file.hpp"
#include "helicam/post/moves.hpp"

namespace helicam::job {

post::Machine load_machine(const std::string& name_or_file, const std::filesystem::path& base_dir) {
  const bool is_file = name_or_file.size() > 5 && name_or_file.substr(name_or_file.size() - 5) == ".toml";
  return post::read_machine(is_file ? base_dir / name_or_file : post::machine_file(postprocessors_dir(), name_or_file));
}

Posted post_toolpath(const toolpath::Toolpath& path, const post::Machine& machine, const PostSettings& s,
                     const post::ProgramHeader& header) {
  post::MoveSettings settings;
  settings.feed_mm_per_min = s.feed_mm_per_min;
  settings.link_feed_mm_per_min = s.feed_mm_per_min;
  settings.plunge_feed_mm_per_min = 0.5 * s.feed_mm_per_min;
  settings.spindle_rpm = s.spindle_rpm;
  settings.tool_number = s.tool_number;
  settings.tool_name = s.tool_name;
  post::ProgramOptions options;
  options.tip_tolerance_mm = s.tip_tolerance_mm;
  options.max_blocks = s.limits.max_blocks;
  post::GcodeOptions gcode;
  gcode.max_bytes = s.limits.max_gcode_bytes;
  Posted out;
  try {
    out.program = post::make_program(post::to_moves(path, settings), machine, options);
    out.gcode = post::emit_gcode(out.program, machine, header, gcode).text;
  } catch (const core::InvalidInput& e) {
    const core::Diagnostic& d = e.diagnostics().front();
    if (d.key != "max_blocks" && d.key != "max_gcode_bytes") throw;
    throw core::InvalidInput({limit_exceeded(s.limits, d.key, s.operation.empty() ? header.program : s.operation, d.message)});
  }
  return out;
}

}  // namespace helicam::job
