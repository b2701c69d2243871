#pragma once
/// \file Job files (TOML): reading, key checking and validation into a design, with every problem
/// reported at once as a diagnostic naming the file, the key, its line, the value and what is allowed.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "helicam/drive/drive_design.hpp"
#include "helicam/job/limits.hpp"
#include "helicam/cad/carrier.hpp"
#include "helicam/collision/check_toolpath.hpp"
#include "helicam/collision/response.hpp"
#include "helicam/post/machine.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/surface/stock.hpp"
#include "helicam/toolpath/plan.hpp"
#include "helicam/toolpath/rough.hpp"
#include "helicam/toolpath/tool.hpp"
#include "helicam/verify/simulation.hpp"

namespace helicam::job {

/// A tool of table [[tool]], known to operations by its name.
struct NamedTool {
  std::string name;      ///< unique among the job's tools
  toolpath::Tool tool;
};

/// Tool-axis policy as the job file names it.
enum class AxisChoice {
  Fixed,     ///< parallel to the part axis (4-axis)
  LeadTilt,  ///< lead/tilt relative to the surface normal and feed direction
  Bisector,  ///< groove bisector
  Auto,      ///< groove bisector, tilted further by the collision checker until the tool body clears
};

/// Share of the gouge tolerance the post's linearization (post_tolerance_mm) and the controller's blending
/// (path_tolerance_mm) each get by default: together they stay within it, as the LinuxCNC motion tests measure.
inline constexpr double kDefaultTrajectoryShare = 0.5;

/// What an operation does (key kind).
enum class OperationKind {
  Finish,      ///< "finish": ball passes on the exact flanks (the strategies of toolpath/plan.hpp)
  Rough,       ///< "rough": layers and rings from the part's blank down to the design offset by stock_to_leave_mm
  SemiFinish,  ///< "semi_finish": a finishing's ball passes on the design offset by stock_to_leave_mm
};

/// Name of a kind in job files and reports: "finish", "rough", "semi_finish".
std::string operation_kind_name(OperationKind kind);

/// A roughing's defaults where the job file gives none: the rings' height error, and the check's gouge tolerance
/// (also its motion miss: a flat end's motion samples lie two of it apart) [mm].
inline constexpr double kDefaultRoughChordTolerance_mm = 0.005;
inline constexpr double kDefaultRoughGougeTolerance_mm = 0.01;
/// A roughing's and a semi-finishing's simulation grid where the job file gives none (verify_cell_mm) [mm].
inline constexpr double kDefaultRoughCell_mm = 0.05;
/// A semi-finishing's defaults: the stock it leaves for the finish, its scallop, chord and gouge tolerances [mm].
inline constexpr double kDefaultSemiStock_mm = 0.05;
inline constexpr double kDefaultSemiScallop_mm = 0.01;
inline constexpr double kDefaultSemiChordTolerance_mm = 0.002;
inline constexpr double kDefaultSemiGougeTolerance_mm = 0.005;

/// An operation of table [[operation]].
struct Operation {
  std::string name;                       ///< unique among the job's operations; names its output files
  OperationKind kind = OperationKind::Finish;  ///< finishing (default), roughing or semi-finishing
  surface::PartKind part = surface::PartKind::WaveGenerator;  ///< the part (or tooth end setup) it cuts
  std::string tool;                       ///< name of a [[tool]]
  toolpath::PlanOptions plan;             ///< finishing: strategy, tolerances, flanks, linking; the axis policy set from `axis`
  toolpath::RoughOptions rough;           ///< roughing: layers, rings, stock to leave, chord tolerance
  /// Roughing: the deepest plunge into material its simulation allows (steps that descend more than they move
  /// sideways, in a run that cuts) [mm], >= 0; deeper fails the operation.
  double max_plunge_mm = 0.1;
  AxisChoice axis = AxisChoice::Fixed;    ///< how the tool axis is chosen
  double feed_mm_per_min = 600.0;         ///< cutting feed [mm/min], > 0
  double rapid_mm_per_min = 10000.0;      ///< rapid traverse for the time estimate [mm/min], > 0
  collision::CheckOptions check;          ///< gouge tolerance and tool-body clearance
  collision::ResponseOptions response;    ///< what to do when the check finds gouges or collisions
  post::Machine machine;                  ///< the machine and controller the G-code is for (postprocessors/<name>.toml)
  /// Tool-tip deviation allowed where the post linearizes [mm], > 0; default half the gouge tolerance.
  double post_tolerance_mm = 0.00025;
  /// Deviation the controller's blending may add to the programmed path [mm] (G64 P, CYCLE832, cycle 32);
  /// the reader sets half the gouge tolerance when the key is absent.
  std::optional<double> path_tolerance_mm;
  double spindle_rpm = 10000.0;           ///< spindle speed [1/min], > 0
  int tool_number = 1;                    ///< T and H number, >= 1
  bool verify = false;                    ///< simulate the material removal as a step of `helicam run`
  verify::SimulationOptions simulation;   ///< grid and stock of that simulation (and of `helicam verify`)
};

/// A table [[stock]]: the blank of one part (a setup, as [[operation]] names it), in that part's frame.
struct PartStock {
  surface::PartKind part = surface::PartKind::WaveGenerator;  ///< the part (or tooth end setup) it is the blank of
  surface::Stock stock;                                       ///< validated: the part fits inside
  int line = 0;                                               ///< line of the table's `part` key in the job file
};

/// A job after reading and validation.
struct Job {
  std::string source;          ///< the file name (or label) the job came from, as diagnostics print it
  drive::DriveDesign design;   ///< the validated design of table [design]
  surface::PartBodyOptions parts;  ///< table [parts]: body sizes, crest truncations, root clearances (defaults when absent)
  cad::CarrierOptions carrier;     ///< table [parts], keys carrier_*: the carrier's thickness, rims and slot corner radius
  std::vector<NamedTool> tools;    ///< tables [[tool]]
  std::vector<Operation> operations;  ///< tables [[operation]], in file order
  Limits limits;                      ///< table [limits]: resource bounds of every operation (defaults when absent)
  std::vector<PartStock> stocks;      ///< tables [[stock]], at most one per part

  /// The [[stock]] of a part; none when the job gives none (the setup sheet then derives one).
  const surface::Stock* stock_of(surface::PartKind part) const;

  /// The tool an operation names (validated to exist).
  const toolpath::Tool& tool_of(const Operation& op) const;
};

/// Where the shipped machine files are: $HELICAM_POSTPROCESSORS when set; else, for an installed program
/// P/bin/helicam, P/share/helicam/postprocessors; a program of the build tree (not installed) reads the
/// postprocessors/ folder of the source tree it was built from.
std::filesystem::path postprocessors_dir();

/// The rule for operation and tool names, which name output files and appear in file headers and G-code comments.
inline constexpr const char* kNameRule =
    "must be 1 to 100 letters, digits, '_', '-' or '.', not starting with '.'";
/// Whether a name (of an operation, a tool, or read back from a toolpath file) follows kNameRule: it can be the stem
/// of a file in the output folder (no separator, not hidden) and holds no comma, '=' or line break.
bool valid_name(const std::string& name);

/// The exact faces of a part of the job's drive, in the frame it is machined in.
surface::PartFaces part_faces(const Job& job, surface::PartKind kind);

/// A value that replaces (or adds) one key of a job file: `--set design.lambda=0.65` or a point of a sweep.
struct KeyOverride {
  std::string key;     ///< design.<key>, parts.<key>, tool.<tool name>.<key> or operation.<operation name>.<key>
  std::string value;   ///< as TOML writes it: 0.65, 40, true, "fixed"
  std::string origin;  ///< the option it came from, for diagnostics ("--set", "--sweep")
};

/// Splits "KEY=VALUE" at the first '='. Throws core::InvalidInput naming `origin` when either side is empty.
KeyOverride parse_override(std::string_view text, const std::string& origin);

/// Parses and validates job text, after applying `overrides` in order. `source` names it in diagnostics.
/// Throws core::InvalidInput listing every problem (syntax, unknown keys, wrong types, missing keys, out-of-range
/// values, inconsistent designs); an override whose key the job file does not allow is reported alone, naming its origin.
Job parse_job(std::string_view text, const std::string& source, const std::vector<KeyOverride>& overrides = {});

/// Checks, without validating the job, that the file reads as TOML and takes the overrides (known keys, TOML
/// values). Throws core::IoError when it cannot be read, core::InvalidInput naming the override's origin.
void check_overrides(const std::filesystem::path& path, const std::vector<KeyOverride>& overrides);

/// Reads and validates a job file. Throws core::IoError when it cannot be read, core::InvalidInput as parse_job.
Job read_job_file(const std::filesystem::path& path, const std::vector<KeyOverride>& overrides = {});

}  // namespace helicam::job
