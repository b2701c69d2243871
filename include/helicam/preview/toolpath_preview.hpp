#pragma once
/// \file A toolpath as a VTK XML PolyData file (.vtp) of polylines. Part frame, mm, radians.
///
/// Screw moves are sampled to PreviewOptions::display_chord_mm (straight chords, as toolpath::sampled()).
/// One polyline per run of consecutive moves that arrive with the same feed kind in the same pass; the
/// point where two runs meet is repeated in both.
///
/// Point data (one tuple per point):
///   "axis"            (Float64, 3 components) unit tool axis
///   "feed_kind"       (Int32) toolpath::FeedKind of the pose: 0 rapid, 1 feed, 2 link, 3 plunge, 4 retract
///                     (for a screw sample: that of the screw's end pose)
///   "move_kind"       (Int32) the motion arriving at the point: 0 none (first pose), 1 linear, 2 screw
///   "pass"            (Int32) pass id, -1 for links and rapids (a screw sample: that of the screw's end pose)
///   "contact_r_mm"    (Float64) contact parameter r
///   "contact_phi_rad" (Float64) contact parameter phi
///   "flank"           (Int32) contact flank, -1 when not touching
///   "flags"           (UInt32) toolpath::PoseFlag bits
///   "pose"            (Int64) index of the pose in the toolpath; for a screw sample the screw's start pose
///   "interpolated"    (UInt8) 1 for a display sample inside a screw, 0 for a pose of the toolpath
/// and, when a GougeReport is given:
///   "gouge"           (UInt8) 1 where the report has a gouge event (a motion event at the nearest sample)
///   "collision"       (UInt8) 1 where it has a collision event
///   "event_depth_mm"  (Float64) largest event depth there (GougeEvent::depth_mm); NaN where no event
/// and, when per-pose clearances are given:
///   "clearance_mm"    (Float64) the given clearance; a screw sample carries the smaller one of its two poses
/// Cell data (one per polyline): "feed_kind" (Int32) and "pass" (Int32) of the run.
/// Field data: "ball_radius_mm" (Float64, 1 tuple).

#include <filesystem>
#include <vector>

#include "helicam/collision/gouge_report.hpp"
#include "helicam/preview/preview_options.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::preview {

/// What the checks found along the path, to be shown on it.
struct ToolpathAnnotations {
  const collision::GougeReport* report = nullptr;  ///< gouge and collision events; nullptr: no such arrays
  std::vector<double> clearance_mm;  ///< per pose (parallel to Toolpath::poses) [mm]; empty: no array
};

/// Writes the toolpath to `path` (.vtp) atomically. Throws core::InvalidInput when moves.size() is not
/// poses.size() - 1, the clearances are not parallel to the poses, a report event names a pose outside the
/// path, or the options are out of range; core::IoError when the file cannot be written.
void write_toolpath_vtp(const std::filesystem::path& path, const toolpath::Toolpath& toolpath,
                        const ToolpathAnnotations& annotations = {}, const PreviewOptions& options = {});

}  // namespace helicam::preview
