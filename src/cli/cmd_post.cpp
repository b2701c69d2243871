#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "commands.hpp"
#include "helicam/core/atomic_file.hpp"
#include "helicam/core/error.hpp"
#include "helicam/job/bounds.hpp"
#include "helicam/job/posting.hpp"
#include "helicam/job/toolpath_csv.hpp"

namespace helicam::cli {

CLI::App* add_post_command(CLI::App& app, PostOptions& options) {
  CLI::App* cmd = app.add_subcommand("post", "Post a saved toolpath (<op>.toolpath.csv) for a machine");
  cmd->add_option("toolpath", options.toolpath_file, "Toolpath file written by helicam run")->required();
  cmd->add_option("--machine", options.machine, "Machine: a name of postprocessors/ or a .toml file")->required();
  cmd->add_option("--out", options.out_file, "G-code file; default: <operation>.<machine extension> beside the toolpath");
  cmd->add_option("--feed", options.feed_mm_per_min, "Cutting feed [mm/min]; default: the toolpath file's (else 600)");
  cmd->add_option("--spindle", options.spindle_rpm, "Spindle speed [1/min]; default: the toolpath file's (else 10000)");
  cmd->add_option("--tool-number", options.tool_number, "T and H number; default: the toolpath file's (else 1)");
  cmd->add_option("--tolerance", options.tip_tolerance_mm,
                  "Tool-tip deviation allowed where the post linearizes [mm]; default: the toolpath file's (else 0.001)");
  cmd->add_option("--max-poses", options.max_poses, "Stop with an error when the toolpath file holds more poses")
      ->check(CLI::Range(std::size_t{1}, job::kMostPoses))
      ->capture_default_str();
  cmd->add_option("--path-tolerance", options.path_tolerance_mm,
                  "Deviation the controller's blending may add (G64 P Q, CYCLE832, cycle 32) [mm]; default: the toolpath file's");
  cmd->add_option("--max-blocks", options.limits.max_blocks,
                  "Stop with an error when the program would have more motion blocks")
      ->check(CLI::Range(std::size_t{1}, job::kMostBlocks))
      ->capture_default_str();
  cmd->add_option("--max-gcode-bytes", options.limits.max_gcode_bytes,
                  "Stop with an error when the G-code would be larger [bytes]")
      ->check(CLI::Range(std::size_t{1}, job::kMostGcodeBytes))
      ->capture_default_str();
  return cmd;
}

namespace {

/// The value of an option when given: within [lo, hi], else a problem naming the option.
template <class T>
void check_range(std::vector<core::Diagnostic>& bad, const char* option, const std::optional<T>& v, double lo, double hi,
                 const char* unit) {
  if (v && !(std::isfinite(static_cast<double>(*v)) && *v >= lo && *v <= hi)) {
    bad.push_back(core::problem(option, static_cast<double>(*v),
                                fmt::format("must be a finite number from {} to {}{}{}", core::format_number(lo),
                                            core::format_number(hi), *unit ? " " : "", unit)));
  }
}

}  // namespace

int run_post(const PostOptions& options) {
  std::vector<core::Diagnostic> bad;
  check_range(bad, "--feed", options.feed_mm_per_min, job::kMinFeed_mm_per_min, job::kMaxFeed_mm_per_min, "mm/min");
  check_range(bad, "--spindle", options.spindle_rpm, job::kMinSpindle_rpm, job::kMaxSpindle_rpm, "1/min");
  check_range(bad, "--tool-number", options.tool_number, 1, job::kMaxToolNumber, "");
  check_range(bad, "--tolerance", options.tip_tolerance_mm, job::kMinPostTolerance_mm, job::kMaxPostTolerance_mm, "mm");
  check_range(bad, "--path-tolerance", options.path_tolerance_mm, job::kMinPathTolerance_mm, job::kMaxPathTolerance_mm, "mm");
  if (!bad.empty()) throw core::InvalidInput(std::move(bad));

  job::ToolpathOrigin origin;
  const toolpath::Toolpath path = job::read_toolpath_csv(options.toolpath_file, &origin, options.max_poses);
  post::Machine machine;
  try {
    machine = job::load_machine(options.machine, std::filesystem::current_path());
  } catch (const core::IoError& e) {
    throw core::InvalidInput({{"", "--machine", 0, 0, options.machine,
                               fmt::format("no such machine ({}); shipped machines are in {}", e.what(),
                                           job::postprocessors_dir().string())}});
  }
  // What the toolpath file says (what helicam run posted), unless an option says otherwise.
  job::PostSettings settings = job::post_settings(origin);
  settings.feed_mm_per_min = options.feed_mm_per_min.value_or(settings.feed_mm_per_min);
  settings.spindle_rpm = options.spindle_rpm.value_or(settings.spindle_rpm);
  settings.tool_number = options.tool_number.value_or(settings.tool_number);
  settings.tip_tolerance_mm = options.tip_tolerance_mm.value_or(settings.tip_tolerance_mm);
  settings.path_tolerance_mm = options.path_tolerance_mm.value_or(settings.path_tolerance_mm);
  settings.limits = options.limits;
  post::ProgramHeader header = job::program_header(origin, path.ball_radius_mm, HELICAM_VERSION);
  if (header.job.empty()) header.job = options.toolpath_file;
  if (options.tip_tolerance_mm || options.path_tolerance_mm) {
    header.tolerances = fmt::format("post tip {} mm, path {} mm", settings.tip_tolerance_mm, settings.path_tolerance_mm);
  }
  const job::Posted posted = job::post_toolpath(path, machine, settings, header);
  // The operation name was checked as the job file checks names: the default output stays beside the toolpath.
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
