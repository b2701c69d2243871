#pragma once
// Subcommands of the helicam program: one options struct and one run function per subcommand.

#include <string>

#include <CLI/CLI.hpp>

namespace helicam::cli {

struct DesignOptions {
  std::string job_file;  ///< the job (TOML) whose [design] is reported
  bool json = false;     ///< print JSON instead of the table
};

/// Registers `helicam design` and returns its subcommand.
CLI::App* add_design_command(CLI::App& app, DesignOptions& options);
/// Runs it; output on stdout. Throws core::InvalidInput / core::IoError.
int run_design(const DesignOptions& options);

}  // namespace helicam::cli
