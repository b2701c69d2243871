#pragma once
/// \file Checking a whole toolpath: every pose exactly, and the motion between consecutive poses at sample
/// spacings derived from the tolerances so that what the sampling can miss is bounded.
///
/// Ball along a move. Let c(t) be the ball centre, t* where its exact distance d to the part is smallest
/// and p* the part point at that distance. Then t* also minimises |c(t) - p*|, so (c* - p*) is normal to
/// the motion there and a sample c_k at distance s/2 from c* has d(c_k) <= sqrt(d*^2 + s^2/4). With
/// t = gouge_tolerance_mm, m = motion_miss_mm and the sample spacing
///     s = 2 sqrt(m (2 (R - t) - m)),
/// every motion whose ball comes deeper than t + m below the surface has a sample deeper than t: it is
/// reported (first order in the helix curvature for screw moves, whose chords bend by < s^2 / (8 rho)).
/// The depth reported for a motion is never more than the true one and short of it by at most
/// sqrt(d*^2 + s^2/4) - d* (= m where the dip just reaches t, about m (R - t) / d* for deeper dips). The
/// bound needs the centre to stay outside the material (depth < R); deeper, the gouge is still reported.
/// Flat and bull ends (axis +z at every pose: 4-axis). The part is its upper faces over a solid body, so the
/// lowest CL height at which the end and the cylinder of radius R above it hold no material is the drop of the
/// tool there (toolpath::drop_cutter, exact on the helicoids); a pose below it by more than gouge_tolerance_mm is a
/// gouge of that depth, measured along the axis (at least the depth normal to the face; equal where the face is
/// normal to the axis). The end lies within the sphere of radius R about the CL point, which keeps the obstacle
/// clearance. Along a move every point of the end moves at most s = 2 m between samples; the depth of the deepest
/// point of the end inside the material changes by at most s / 2 between a sample and its neighbours, so every
/// motion whose end comes deeper than t + m into the material has a sample deeper than t.
/// Bodies along a move. Samples are also close enough that no body point moves more than
/// 2 body_motion_miss_mm between them; distances are 1-Lipschitz, so a body clearance between samples is
/// at most body_motion_miss_mm smaller than the smaller one of its neighbouring samples.
/// Linear moves interpolate the axis on the great circle; screw moves are sampled with
/// toolpath::sample_screw.
/// Periods. Where the part repeats about its axis (GougeChecker::rotational_periods, verified on its faces
/// and mesh), a pose or move that is an earlier one turned by whole periods, verified on the path itself
/// to 1e-9 mm and 1e-9 rad, has the same distances to every surface; its representative's result stands
/// for it when that result has no event and clears every threshold by the verification's margin (about
/// 1e-7 mm). Every other pose and move, and every copy of a representative that gouges, collides or comes
/// that close, is checked in full (src/collision/period_proof.hpp).

#include <vector>

#include "helicam/collision/gouge_checker.hpp"
#include "helicam/collision/gouge_report.hpp"
#include "helicam/core/error.hpp"
#include "helicam/core/execution.hpp"
#include "helicam/toolpath/tool.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::collision {

struct CheckOptions {
  /// A cutting part (ball, flute) may reach this far below the exact surface before it is a gouge [mm], > 0.
  double gouge_tolerance_mm = 0.5e-3;
  /// The cutting parts are checked against the design offset by this (a roughing's stock to leave): the tool grown by
  /// it (toolpath::grown_tool), the non-cutting bodies against the design itself [mm], >= 0.
  double stock_to_leave_mm = 0.0;
  /// Gap the non-cutting bodies (neck, shank, holder) must keep to the part, and every body to the obstacles [mm], >= 0.
  double clearance_mm = 0.1;
  /// Ball gouges between motion samples deeper than gouge_tolerance_mm plus this are never missed [mm], > 0; sets the ball spacing.
  double motion_miss_mm = 0.5e-3;
  /// A body clearance between motion samples is at most this much smaller than at the samples [mm], > 0.
  double body_motion_miss_mm = 0.05;
  /// Cone sections are split into pieces whose radius changes by at most this; each piece is checked with its largest radius [mm], > 0.
  double cone_step_mm = 0.05;
  /// Clearances are measured up to the required one plus this; larger ones are only known to be larger [mm], >= 0.
  double clearance_report_range_mm = 1.0;
  /// Check the motion between consecutive poses, not only the poses.
  bool check_motion = true;
  /// Check flute, neck, shank and holder; false: the ball only.
  bool check_bodies = true;
  /// Prove the poses and moves that repeat a checked one turned by whole periods of the part instead of
  /// checking them again (see the file comment); false: check every one.
  bool prove_by_symmetry = true;
};

/// Problems with the options; key = the field name ("gouge_tolerance_mm", ...), no file.
std::vector<core::Diagnostic> validate(const CheckOptions& options);

/// Every event of one tool position (exact ball check, body checks), with the clearance of each body.
struct PositionCheck {
  std::vector<GougeEvent> events;             ///< pose index and move fields left at their defaults
  std::vector<BodyClearance> part_clearance;  ///< per body of the tool
  std::vector<BodyClearance> obstacle_clearance;
};

/// Checks the tool at one pose: ball gouge from the exact distance of its centre (a ball touching its
/// contact point at exactly R is clear), a flat or bull end and its flutes by the drop, a ball's flute with the gouge
/// tolerance, neck/shank/holder with the clearance. Throws core::InvalidInput for bad options or tool (keys prefixed
/// "tool."), and for a flat or bull end whose axis is not +z ("tool.shape").
PositionCheck check_pose(const GougeChecker& checker, const toolpath::Pose& pose, const toolpath::Tool& tool,
                         const CheckOptions& options = {});

/// Checks every pose and the motion between consecutive poses (see the file comment for the spacing).
/// Throws core::InvalidInput for bad options, an invalid tool (keys "tool.<field>"), a path planned for a
/// different tool radius ("tool.radius_mm") or a flat or bull end at a pose whose axis is not +z ("tool.shape"). Gouges and collisions are events in the report, never exceptions.
/// Runs on execution.threads (the report is the same whatever the count), counts the poses and moves checked in
/// execution.work and throws core::Cancelled within a fraction of a second of execution.stop being set.
GougeReport check_toolpath(const GougeChecker& checker, const toolpath::Toolpath& path, const toolpath::Tool& tool,
                           const CheckOptions& options = {}, const core::Execution& execution = {});

/// Spacing of the motion samples of the tool's end (file comment): of a ball's centre, 2 sqrt(m (2 (R - t) - m));
/// of every point of a flat or bull end, 2 m [mm].
double end_sample_spacing_mm(const toolpath::Tool& tool, const CheckOptions& options);

}  // namespace helicam::collision
