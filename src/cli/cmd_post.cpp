#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "commands.hpp"
#include "helicam/core/atomic_file.hpp"
#include "helicam/core/error.hpp"
#include "helicam/job/posting.hpp"
#include "helicam/job/toolpath_csv.hpp"

namespace helicam::cli {

CLI::App* add_post_command(CLI::App& app, PostOptions& options) {
  CLI::App* cmd = app.add_subcommand("post", "Post a saved toolpath (<op>.toolpath.csv) for a machine");
  cmd->add_option("toolpath", options.toolpath_file, "Toolpath file written by helicam run")->required();
  cmd->add_option("--machine", options.machine, "Machine: a name of postprocessors/ or a .toml file")->required();
  cmd->add_option("--out", options.out_file, "G-code file; default: <operation>.<machine extension> beside the toolpath");
  cmd->add_option("--feed", options.settings.feed_mm_per_min, "Cutting feed [mm/min]")->capture_default_str();
  cmd->add_option("--spindle", options.settings.spindle_rpm, "Spindle speed [1/min]")->capture_default_str();
  cmd->add_option("--tool-number", options.settings.tool_number, "T and H number")->capture_default_str();
  cmd->add_option("--tolerance", options.settings.tip_tolerance_mm,
                  "Tool-tip deviation allowed where the post linearizes [mm]")
      ->capture_default_str();
  cmd->add_option("--max-blocks", options.settings.limits.max_blocks,
                  "Stop with an error when the program would have more motion blocks")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-gcode-bytes", options.settings.limits.max_gcode_bytes,
                  "Stop with an error when the G-code would be larger [bytes]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return cmd;
}

int run_post(const PostOptions& options) {
  std::vector<core::Diagnostic> bad;
  const job::PostSettings& s = options.settings;
  if (!(s.feed_mm_per_min > 0.0)) bad.push_back(core::problem("--feed", s.feed_mm_per_min, "must be > 0 mm/min"));
  if (!(s.spindle_rpm > 0.0)) bad.push_back(core::problem("--spindle", s.spindle_rpm, "must be > 0 1/min"));
  if (s.tool_number < 1) bad.push_back(core::problem("--tool-number", s.tool_number, "must be an integer >= 1"));
  if (!(s.tip_tolerance_mm > 0.0)) bad.push_back(core::problem("--tolerance", s.tip_tolerance_mm, "must be > 0 mm"));
  if (!bad.empty()) throw core::InvalidInput(std::move(bad));

  job::ToolpathOrigin origin;
  const toolpath::Toolpath path = job::read_toolpath_csv(options.toolpath_file, &origin);
  post::Machine machine;
  try {
    machine = job::load_machine(options.machine, std::filesystem::current_path());
  } catch (const core::IoError& e) {
    throw core::InvalidInput({{"", "--machine", 0, 0, options.machine,
                               fmt::format("no such machine ({}); shipped machines are in {}", e.what(),
                                           job::postprocessors_dir().string())}});
  }
  job::PostSettings settings = options.settings;
  settings.tool_name = origin.tool;
  post::ProgramHeader header;
  header.program = origin.operation.empty() ? "helicam" : origin.operation;
  header.job = options.toolpath_file;
  header.part = origin.part;
  header.tool = fmt::format("{} (ball R {} mm)", origin.tool, path.ball_radius_mm);
  header.tolerances = fmt::format("post tip {} mm", settings.tip_tolerance_mm);
  header.version = HELICAM_VERSION;
  const job::Posted posted = job::post_toolpath(path, machine, settings, header);
  const std::filesystem::path out =
      options.out_file.empty()
          ? std::filesystem::path(options.toolpath_file).parent_path() /
                ((origin.operation.empty() ? std::string("program") : origin.operation) + "." + machine.dialect.extension)
          : std::filesystem::path(options.out_file);
  core::write_file_atomically(out, posted.gcode);
  const std::string line = fmt::format("{}: {} motion blocks ({} screws as one block), {} bytes, for {}\n",
                                       out.string(), posted.program.stats.motion_blocks,
                                       posted.program.stats.screw_single_blocks, posted.gcode.size(), machine.name);
  std::fwrite(line.data(), 1, line.size(), stdout);
  return 0;
}

}  // namespace helicam::cli
