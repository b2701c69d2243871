// The helicam program. Data goes to stdout, diagnostics and logs to stderr.
// Exit status: 0 success, 1 internal error, 2 invalid input or usage, 3 a file could not be read or written,
// 4 an operation failed its gouge, collision or simulated-cut check (its reports are written, its G-code is not)
// or a job of a batch failed, 130 stopped by Ctrl-C (SIGINT) or SIGTERM at a step boundary.

#include <exception>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "helicam/core/execution.hpp"
#include "interrupt.hpp"
#include "helicam/core/error.hpp"

namespace {

constexpr int kExitInternal = 1;
constexpr int kExitInvalidInput = 2;
constexpr int kExitIo = 3;

}  // namespace

int main(int argc, char** argv) {
  auto log = spdlog::stderr_color_mt("helicam");
  log->set_pattern("helicam: %^%l%$: %v");
  spdlog::set_default_logger(log);

  CLI::App app{"helicam: CAM for the asymmetric oscillating-teeth end face harmonic drive"};
  app.require_subcommand(1);
  app.fallthrough();  // -v and -q may follow the subcommand
  bool verbose = false;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "Also log debug messages");
  app.add_flag("-q,--quiet", quiet, "Log only warnings and errors; no progress display");
  app.set_version_flag("--version", std::string(HELICAM_VERSION));
  helicam::cli::DesignOptions design;
  CLI::App* design_cmd = helicam::cli::add_design_command(app, design);
  helicam::cli::CadOptions cad;
  CLI::App* cad_cmd = helicam::cli::add_cad_command(app, cad);
  helicam::cli::RunOptions run;
  CLI::App* run_cmd = helicam::cli::add_run_command(app, run);
  helicam::cli::RunOptions verify;
  CLI::App* verify_cmd = helicam::cli::add_verify_command(app, verify);
  helicam::cli::RunOptions preview;
  CLI::App* preview_cmd = helicam::cli::add_preview_command(app, preview);
  helicam::cli::PostOptions post;
  CLI::App* post_cmd = helicam::cli::add_post_command(app, post);
  helicam::cli::BatchOptions batch;
  CLI::App* batch_cmd = helicam::cli::add_batch_command(app, batch);
  helicam::cli::BatchMergeOptions merge;
  CLI::App* merge_cmd = helicam::cli::add_batch_merge_command(app, merge);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitInvalidInput;
  }

  spdlog::set_level(quiet ? spdlog::level::warn : verbose ? spdlog::level::debug : spdlog::level::info);
  run.quiet = verify.quiet = preview.quiet = batch.quiet = quiet;

  try {
    if (batch_cmd->parsed()) return helicam::cli::run_batch_command(batch);
    if (merge_cmd->parsed()) return helicam::cli::run_batch_merge(merge);
    if (design_cmd->parsed()) return helicam::cli::run_design(design);
    if (cad_cmd->parsed()) return helicam::cli::run_cad(cad);
    if (run_cmd->parsed()) return helicam::cli::run_run(run);
    if (verify_cmd->parsed()) return helicam::cli::run_verify(verify);
    if (post_cmd->parsed()) return helicam::cli::run_post(post);
    if (preview_cmd->parsed()) return helicam::cli::run_preview(preview);
  } catch (const helicam::core::Cancelled&) {
    spdlog::error("interrupted: stopped at a step boundary; no output of the unfinished step was published");
    return helicam::cli::kExitInterrupted;
  } catch (const helicam::core::InvalidInput& e) {
    for (const auto& d : e.diagnostics()) spdlog::error("{}", helicam::core::format(d));
    return kExitInvalidInput;
  } catch (const helicam::core::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitIo;
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", e.what());
    return kExitInternal;
  }
  return kExitInternal;
}
