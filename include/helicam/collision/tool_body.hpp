#pragma once
/// \file The tool's envelope (toolpath::envelope) as axis pieces with one radius each, the form the
/// collision checks use: every body point lies within `radius_mm` of its piece of the axis. Cylinders are
/// one piece; cones (tapered flutes, holder cones) are split into short pieces checked with the largest
/// radius of each, which is conservative (the checked solid contains the real one). Each piece is a
/// flat-ended cylinder: only part points whose axial station lies on the piece count, so the upper half of
/// the ball (which touches the part at its contact) is not mistaken for the neck or shank above it. Where a
/// piece is wider than its neighbour, its window is extended past that end by `end_reach_mm` and the points
/// there are measured to the axis end point, which covers the exposed annular end face conservatively.
/// The top of the last piece is extended the same way. Lengths in mm, axial stations from the ball tip.

#include <vector>

#include <Eigen/Core>

#include "helicam/toolpath/tool.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::collision {

/// One axial piece of the tool above its end.
struct BodyPiece {
  toolpath::ToolPart part = toolpath::ToolPart::Flute;  ///< flute, neck, shank or holder
  int holder_index = -1;       ///< index in Tool::holder for holder pieces, else -1
  double z_begin_mm = 0.0;     ///< lower station from the tip [mm]
  double z_end_mm = 0.0;       ///< upper station from the tip [mm]
  double radius_mm = 0.0;      ///< largest radius of the section over the piece [mm]
  bool cutting = false;        ///< part of the cutting edge (the flutes): checked with the gouge tolerance
  double extend_below_mm = 0.0;  ///< window extension below z_begin [mm] (the piece below is narrower)
  double extend_above_mm = 0.0;  ///< window extension above z_end [mm] (the piece above is narrower, or none)
};

/// The pieces above the end, tip first. Zero-length sections are skipped. A cone section whose radius
/// changes by more than cone_step_mm is split into ceil(|dr| / cone_step_mm) equal pieces. The flute of
/// a cylindrical ball mill starts at the ball's equator (station R), a bull nose's at its corner's top (station r),
/// a flat end mill's at the tip.
std::vector<BodyPiece> body_pieces(const toolpath::Tool& tool, double cone_step_mm, double end_reach_mm);

/// End points of a piece's axis segment for a pose: CL point + (z - r) axis, r the corner radius (the CL point's
/// height above the tip: toolpath::corner_radius_of) [mm].
inline Eigen::Vector3d piece_point(const toolpath::Pose& pose, double corner_radius_mm, double z_from_tip_mm) {
  return pose.center_mm + (z_from_tip_mm - corner_radius_mm) * pose.axis;
}

}  // namespace helicam::collision
