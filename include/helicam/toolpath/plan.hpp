#pragma once
/// \file The one-shot planner: finishing toolpath for a set of flanks of one part, with its reachability
/// and every problem as data. Part frame, mm, rad.

#include <cstddef>
#include <optional>
#include <vector>

#include "helicam/core/error.hpp"
#include "helicam/core/execution.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/toolpath/linking.hpp"
#include "helicam/toolpath/reachability.hpp"
#include "helicam/toolpath/strategy.hpp"
#include "helicam/toolpath/tool.hpp"
#include "helicam/toolpath/tool_axis.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::toolpath {

struct PlanOptions {
  Strategy strategy = Strategy::Helix;          ///< helix (r = const) or radial (phi = const) passes
  Ordering ordering = Ordering::ZigZag;         ///< pass ordering
  FlankSelection flanks = FlankSelection::All;  ///< flanks to finish
  double scallop_mm = 0.002;                    ///< target scallop height between passes [mm], in (0, R)
  double chord_tolerance_mm = 0.001;            ///< chord error along a pass and across crest pivots [mm], > 0
  /// Chords that can cut into the part (crest pivots, radial and pencil chords) are sized to 80 % of this when
  /// it is tighter than chord_tolerance_mm, so the path keeps the gouge budget the check enforces [mm], > 0.
  double gouge_tolerance_mm = 0.0005;
  bool pencil_passes = true;                    ///< add one pencil pass along each root between selected flanks
  std::optional<double> r_min_mm;               ///< inner contact radius [mm]; default: the part's inner radius
  std::optional<double> r_max_mm;               ///< outer contact radius [mm]; default: the part's outer radius
  ToolAxisPolicy axis = FixedAxis{};            ///< tool-axis policy
  AxisSmoothing smoothing;                      ///< axis smoothing and the axis step bound
  LinkOptions linking;                          ///< links, retracts and rapids
  /// Most poses the path may hold, >= 1: planning stops before it builds more, with a problem keyed "max_poses"
  /// and exceeded = core::Limit::Poses (ok = false), instead of exhausting memory on tolerances far tighter than a machine resolves.
  std::size_t max_poses = 2'000'000;
};

/// Smallest scallop, chord and gouge tolerance the planner accepts [mm]: 1 nm, far below any machine's resolution.
inline constexpr double kMinTolerance_mm = 1e-6;
/// Smallest axis step bound the planner accepts [rad].
inline constexpr double kMinAxisStep_rad = 1e-6;

/// Every problem with the options for this tool and part: key = the field ("scallop_mm",
/// "chord_tolerance_mm", "r_min_mm", "smoothing.max_step_rad", "linking.clearance_mm", ...).
std::vector<core::Diagnostic> validate(const PlanOptions& options, const Tool& tool, const surface::PartFaces& part);

struct PlanStats {
  int passes = 0;
  int poses = 0;
  int screw_moves = 0;
  int linear_moves = 0;
  double stepover_mm = 0.0;       ///< stepover from the scallop target [mm]
  double pass_length_mm = 0.0;    ///< ball-centre length of the passes alone, links excluded [mm]
  double max_axis_step_rad = 0.0; ///< largest axis change over one move [rad]
};

struct PlanResult {
  Toolpath path;                           ///< empty when problems holds an input error
  ReachabilityReport reach;                ///< reachable bands, pencil points and residuals
  std::vector<core::Diagnostic> problems;  ///< input errors (path empty) and findings (axis goal missed, flank unreachable)
  PlanStats stats;
  bool ok = false;                         ///< a path was planned
};

/// Whether flank k of the part belongs to a selection, and the indices of all that do.
bool selected(const surface::PartFaces& part, int k, FlankSelection selection);
std::vector<int> selected_flanks(const surface::PartFaces& part, FlankSelection selection);

/// Finishing toolpath for the selected flanks of a part: validates the tool and options (problems name the
/// key; tool keys are prefixed "tool."; a tool other than a ball end mill is "tool.shape"), computes reachability, builds the passes, sets the tool axes, links.
/// Polls execution.stop at every pass (throws core::Cancelled).
PlanResult plan_finishing(const surface::PartFaces& part, const Tool& tool, const PlanOptions& options = {},
                          const core::Execution& execution = {});

}  // namespace helicam::toolpath
