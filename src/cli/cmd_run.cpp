#include <cmath>
#include <cstdio>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "helicam/job/job_file.hpp"
#include "helicam/job/run.hpp"

namespace helicam::cli {

CLI::App* add_run_command(CLI::App& app, RunOptions& options) {
  CLI::App* cmd = app.add_subcommand(
      "run", "Plan, check and write every operation of a job: DIR/<op>.toolpath.csv, <op>.gouge.json, report.json");
  cmd->add_option("job", options.job_file, "Job file (TOML) with [design], [[tool]] and [[operation]]")->required();
  cmd->add_option("--out", options.out_dir, "Output directory, created when missing")->required();
  return cmd;
}

int run_run(const RunOptions& options) {
  const job::Job job = job::read_job_file(options.job_file);
  if (job.operations.empty()) {
    throw core::InvalidInput({{job.source, "operation", 0, 0, "",
                               "the job has no [[operation]]: nothing to run (helicam design and helicam cad need none)"}});
  }
  const job::RunResult result = job::run_job(job, options.out_dir);
  std::string out = fmt::format("operations of {} in {}\n", job.source, options.out_dir);
  out += fmt::format("  {:<16} {:<15} {:>6} {:>8} {:>10} {:>8} {:>9} {:>10} {:>10} {:>10}  {}\n", "operation", "part",
                     "passes", "poses", "cut [m]", "time", "band min", "residual", "gouge", "clearance", "result");
  for (const job::OperationSummary& s : result.operations) {
    const std::string clearance =
        std::isfinite(s.min_body_clearance_mm) ? fmt::format("{:.3f} mm", s.min_body_clearance_mm) : "clear";
    out += fmt::format("  {:<16} {:<15} {:>6} {:>8} {:>10.2f} {:>6.1f} m {:>8.0f}% {:>7.4f} mm {:>7.2f} um {:>10}  {}\n",
                       s.name, s.part, s.passes, s.poses, s.cut_length_mm / 1000.0, s.machining_time_min,
                       100.0 * s.min_band_fraction, s.max_root_residual_mm, 1000.0 * std::max(0.0, s.worst_gouge_mm),
                       clearance, s.ok ? "ok" : "FAILED: " + s.error);
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
  for (const job::OperationSummary& s : result.operations) {
    for (const std::string& f : s.findings) spdlog::warn("{}: {}", s.name, f);
  }
  return result.ok() ? 0 : 4;
}

}  // namespace helicam::cli
