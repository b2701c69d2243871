#pragma once
// Subcommands of the helicam program: one options struct and one run function per subcommand.

#include <string>

#include <CLI/CLI.hpp>

#include "helicam/job/cad_export.hpp"
#include "helicam/job/posting.hpp"

namespace helicam::cli {

struct DesignOptions {
  std::string job_file;  ///< the job (TOML) whose [design] is reported
  bool json = false;     ///< print JSON instead of the table
};

/// Registers `helicam design` and returns its subcommand.
CLI::App* add_design_command(CLI::App& app, DesignOptions& options);
/// Runs it; output on stdout. Throws core::InvalidInput / core::IoError.
int run_design(const DesignOptions& options);

struct CadOptions {
  std::string job_file;                 ///< the job whose parts are built
  std::string out_dir;                  ///< where the STEP and STL files go
  job::CadExportOptions export_options; ///< mesh and fit tolerances
};

/// Registers `helicam cad`.
CLI::App* add_cad_command(CLI::App& app, CadOptions& options);
/// Runs it: files in the output directory, the table on stdout, notes as warnings on stderr.
int run_cad(const CadOptions& options);

struct RunOptions {
  std::string job_file;             ///< the job whose operations run
  std::string out_dir;              ///< where toolpaths, gouge reports and report.json go
  bool png = false;                 ///< render a PNG per operation (needs an X display, e.g. Xvfb)
  int width_px = 1024;              ///< PNG width
  int height_px = 768;              ///< PNG height
  std::string color_by = "feed_kind";  ///< toolpath array the PNG colours by
};

/// Registers `helicam run`.
CLI::App* add_run_command(CLI::App& app, RunOptions& options);
/// Runs it: files in the output directory, a table on stdout, findings as warnings on stderr; exit 4 when an
/// operation fails its gouge/collision check (or its simulated cut, when simulated).
int run_run(const RunOptions& options);

/// Registers `helicam preview` (plans and checks, writes previews and PNGs; no G-code).
CLI::App* add_preview_command(CLI::App& app, RunOptions& options);
int run_preview(const RunOptions& options);

/// Registers `helicam verify` (the same options as run).
CLI::App* add_verify_command(CLI::App& app, RunOptions& options);
/// Runs every operation with the material-removal simulation; exit 4 when a gouge or scallop limit is exceeded.
int run_verify(const RunOptions& options);

struct PostOptions {
  std::string toolpath_file;   ///< <op>.toolpath.csv from helicam run
  std::string machine;         ///< machine name or .toml file
  std::string out_file;        ///< G-code file; empty: beside the toolpath
  job::PostSettings settings;  ///< feed, spindle, tool number, tolerance
};

/// Registers `helicam post`.
CLI::App* add_post_command(CLI::App& app, PostOptions& options);
/// Re-posts a saved toolpath for a machine.
int run_post(const PostOptions& options);

}  // namespace helicam::cli
