// The helicam program. Data goes to stdout, diagnostics and logs to stderr.
// Exit status: 0 success, 1 internal error, 2 invalid input or usage, 3 a file could not be read or written,
// 4 an operation failed its gouge, collision or simulated-cut check (its reports are written, its G-code is not).

#include <exception>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "commands.hpp"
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

  try {
    if (design_cmd->parsed()) return helicam::cli::run_design(design);
    if (cad_cmd->parsed()) return helicam::cli::run_cad(cad);
    if (run_cmd->parsed()) return helicam::cli::run_run(run);
    if (verify_cmd->parsed()) return helicam::cli::run_verify(verify);
    if (post_cmd->parsed()) return helicam::cli::run_post(post);
    if (preview_cmd->parsed()) return helicam::cli::run_preview(preview);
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
