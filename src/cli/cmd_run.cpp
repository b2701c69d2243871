#include <cmath>
#include <cstdio>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "interrupt.hpp"
#include "progress.hpp"
#include "set_option.hpp"
#include "helicam/job/job_file.hpp"
#include "helicam/job/run.hpp"

namespace helicam::cli {

namespace {

/// The operations' table, with the simulated figures when `verified`.
std::string summary_table(const job::Job& job, const std::string& out_dir, const job::RunResult& result) {
  std::string out = fmt::format("operations of {} in {}\n", job.source, out_dir);
  out += fmt::format("  {:<16} {:<15} {:>6} {:>8} {:>10} {:>8} {:>9} {:>10} {:>10} {:>10} {:>20} {:>7}  {}\n",
                     "operation", "part", "passes", "poses", "cut [m]", "time", "band min", "residual", "gouge",
                     "clearance", "machine", "blocks", "result");
  for (const job::OperationSummary& s : result.operations) {
    const std::string clearance =
        std::isfinite(s.min_body_clearance_mm) ? fmt::format("{:.3f} mm", s.min_body_clearance_mm) : "clear";
    // A roughing has no band or root residual (it leaves its stock everywhere): its layers and rings instead.
    const bool rough = s.kind == "rough";
    const std::string band = rough ? fmt::format("{} layers", s.layers) : fmt::format("{:.0f}%", 100.0 * s.min_band_fraction);
    const std::string residual = rough ? fmt::format("{} rings", s.rings) : fmt::format("{:.4f} mm", s.max_root_residual_mm);
    out += fmt::format(
        "  {:<16} {:<15} {:>6} {:>8} {:>10.2f} {:>6.1f} m {:>9} {:>10} {:>7.2f} um {:>10} {:>20} {:>7}  {}\n", s.name,
        s.part, s.passes, s.poses, s.cut_length_mm / 1000.0, s.machining_time_min, band, residual,
        1000.0 * std::max(0.0, s.worst_gouge_mm), clearance, s.machine, s.blocks, s.ok ? "ok" : "FAILED: " + s.error);
  }
  bool any = false, any_rough = false;
  for (const job::OperationSummary& s : result.operations) {
    any = any || (s.verified && s.kind == "finish");
    any_rough = any_rough || (s.verified && s.kind != "finish");
  }
  if (any_rough) {
    out += fmt::format("  simulated roughing and semi-finishing, against the target (the design + the stock to leave):\n"
                       "  {:<16} {:>12} {:>12} "
                       "{:>12} {:>14} {:>9} {:>13} {:>13} {:>10} {:>9} {:>8}\n",
                       "operation", "below", "most left", "mean left", "removed", "air cut", "depth of cut",
                       "width of cut", "plunge", "steepest", "time");
    for (const job::OperationSummary& s : result.operations) {
      if (!s.verified || s.kind == "finish") continue;
      out += fmt::format("  {:<16} {:>9.3f} um {:>9.4f} mm {:>9.4f} mm {:>10.0f} mm3 {:>8.1f}% {:>10.3f} mm {:>10.3f} mm "
                         "{:>7.3f} mm {:>5.1f} deg {:>6.1f} s\n",
                         s.name, 1e3 * s.sim_max_gouge_mm, s.sim_max_left_mm, s.sim_mean_left_mm, s.sim_removed_mm3,
                         100.0 * s.sim_air_cut_fraction, s.sim_max_axial_engagement_mm, s.sim_max_radial_engagement_mm,
                         s.sim_max_plunge_mm, s.sim_steepest_descent_deg, s.sim_seconds);
    }
  }
  if (any) {
    out += fmt::format("  simulated cut:\n  {:<16} {:>10} {:>12} {:>12} {:>14} {:>12} {:>8}\n", "operation", "gouge",
                       "max scallop", "mean scallop", "root residual", "uncut band", "time");
    for (const job::OperationSummary& s : result.operations) {
      if (!s.verified || s.kind != "finish") continue;
      out += fmt::format("  {:<16} {:>7.3f} um {:>9.3f} um {:>9.3f} um {:>8.4f} mm{} {:>8.3f} mm2 {:>6.1f} s\n", s.name,
                         1e3 * s.sim_max_gouge_mm, 1e3 * s.sim_max_scallop_mm, 1e3 * s.sim_mean_scallop_mm,
                         s.sim_root_residual_mm, s.sim_root_residual_capped ? "+" : " ", s.sim_uncut_band_area_mm2,
                         s.sim_seconds);
    }
  }
  if (!result.parts.empty()) {
    out += fmt::format("  each part after its last simulated operation, its material model cut from the blank or from "
                       "the design + verify_allowance_mm:\n  {:<16} {:<9} {:<16} {:>10} {:>12} {:>12} {:>12}  {}\n",
                       "part", "from", "last operation", "gouge", "max scallop", "most left", "against", "where [mm]");
    for (const job::PartSummary& p : result.parts) {
      const bool finish = p.relative_to == "design";
      out += fmt::format("  {:<16} {:<9} {:<16} {:>7.3f} um {:>12} {:>9.4f} mm {:>12}  ({:.2f}, {:.2f})\n", p.part,
                         p.begun_from == "blank" ? "blank" : "allowance", p.operations.back(), 1e3 * p.max_gouge_mm,
                         finish ? fmt::format("{:.3f} um", 1e3 * p.max_scallop_mm) : std::string("-"), p.most_left_mm,
                         finish ? std::string("design") : fmt::format("design+{}", p.stock_to_leave_mm),
                         p.most_left_x_mm, p.most_left_y_mm);
    }
  }
  return out;
}

void add_common(CLI::App* cmd, RunOptions& options) {
  cmd->add_option("job", options.job_file, "Job file (TOML) with [design], [[tool]] and [[operation]]")->required();
  cmd->add_option("--out", options.out_dir, "Output directory, created when missing")->required();
  cmd->add_flag("--png", options.png, "Also render DIR/preview_<operation>.png (drawn on a private Xvfb: no display needed)");
  cmd->add_option("--width", options.width_px, "PNG width [px]")->capture_default_str();
  cmd->add_option("--height", options.height_px, "PNG height [px]")->capture_default_str();
  cmd->add_option("--threads", options.threads, "Threads for checking and simulation (0: all cores); outputs are the same")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  add_set_option(cmd, options.set);
  cmd->add_option("--color-by", options.color_by,
                  "Toolpath array the PNG colours by: feed_kind, pass, move_kind, flank, contact_r_mm, gouge, ...")
      ->capture_default_str();
}

job::RunOptions job_options(const RunOptions& o) {
  job::RunOptions r;
  r.version = HELICAM_VERSION;
  r.png = o.png;
  r.render.width_px = o.width_px;
  r.render.height_px = o.height_px;
  r.render.color_by = o.color_by;
  return r;
}

int run_job(const RunOptions& cli, job::RunOptions options) {
  install_interrupt_handlers();  // before the job file is read: a signal then still ends with 130, nothing written
  const job::Job job = job::read_job_file(cli.job_file, set_overrides(cli.set));
  if (stop_requested.load()) return kExitInterrupted;
  const std::string& out_dir = cli.out_dir;
  if (job.operations.empty()) {
    throw core::InvalidInput({{job.source, "operation", 0, 0, "",
                               "the job has no [[operation]]: nothing to run (helicam design and helicam cad need none)"}});
  }
  job::RunResult result;
  {
    ProgressDisplay progress(!cli.quiet);
    options.execution.threads = cli.threads;
    options.execution.stop = &stop_requested;
    options.execution.on_step = [&](const core::StepInfo& step) { progress.step(step); };
    options.execution.work = progress.work();
    result = job::run_job(job, out_dir, options);
  }
  const std::string out = summary_table(job, out_dir, result);
  std::fwrite(out.data(), 1, out.size(), stdout);
  for (const job::OperationSummary& s : result.operations) {
    for (const std::string& f : s.findings) spdlog::warn("{}: {}", s.name, f);
    if (!s.ok) spdlog::error("operation {} failed: {}", s.name, s.error);  // errors go to stderr, not only the table
  }
  for (const job::OperationSummary& s : result.operations) {
    if (s.input_error) return 2;  // e.g. a pose out of the machine's travel: the job does not fit the machine
  }
  return result.ok() ? 0 : 4;
}

}  // namespace

CLI::App* add_job_command(CLI::App& app, JobCommand kind, RunOptions& options) {
  CLI::App* cmd = nullptr;
  switch (kind) {
    case JobCommand::Run:
      cmd = app.add_subcommand("run",
                               "Plan, check and post every operation: DIR/<op>.ngc (machine extension), "
                               "<op>.toolpath.csv, <op>.gouge.json, preview.vtm, report.json");
      break;
    case JobCommand::Verify:
      cmd = app.add_subcommand("verify",
                               "Run every operation and simulate what its G-code cuts: DIR/<op>.deviation.json/.vti");
      break;
    case JobCommand::Preview:
      cmd = app.add_subcommand(
          "preview", "Plan and check every operation; write DIR/preview.vtm (ParaView) and, with --png, pictures");
      break;
  }
  add_common(cmd, options);
  return cmd;
}

int run_job_command(JobCommand kind, const RunOptions& options) {
  job::RunOptions r = job_options(options);
  r.verify_all = kind == JobCommand::Verify;
  r.post = kind != JobCommand::Preview;
  return run_job(options, r);
}

}  // namespace helicam::cli
