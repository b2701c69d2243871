#pragma once
/// \file The cutting tool: a ball end mill (optionally tapered) on a neck and shank, held by a holder made
/// of cylinder and cone segments. Plain data with documented defaults; lengths in mm, angles in radians,
/// axial positions measured from the ball tip along the tool axis.

#include <string>
#include <vector>

#include "helicam/core/error.hpp"

namespace helicam::toolpath {

/// One holder piece: a cylinder (equal radii) or a cone frustum, stacked upward from the shank's top.
struct HolderSegment {
  double length_mm = 20.0;        ///< axial length [mm], > 0
  double radius_bottom_mm = 8.0;  ///< radius at the lower end (toward the tool tip) [mm], > 0
  double radius_top_mm = 8.0;     ///< radius at the upper end [mm], > 0
};

/// A ball end mill. The ball centre is the CL point; the cutting part above the ball is a cylinder of the
/// ball radius, or a cone tangent to the ball for a tapered ball mill.
struct Tool {
  double radius_mm = 1.0;             ///< ball radius R [mm], > 0
  double flute_length_mm = 6.0;       ///< cutting length from the tip along the axis [mm], >= radius_mm
  double taper_angle_rad = 0.0;       ///< half-angle of the cutting cone tangent to the ball [rad], in [0, pi/4]; 0: cylindrical flutes
  double neck_radius_mm = 0.9;        ///< radius of the relieved neck above the flutes [mm], > 0, <= cutting radius at the flute top
  double neck_length_mm = 10.0;       ///< neck length above the flutes [mm], >= 0
  double shank_radius_mm = 3.0;       ///< shank radius [mm], >= neck_radius_mm
  double shank_length_mm = 30.0;      ///< visible shank length between neck and holder [mm], > 0
  std::vector<HolderSegment> holder = std::vector<HolderSegment>(1);  ///< holder pieces from the shank upward (default: one 20 x 8 mm cylinder); may be empty
};

/// Which part of the tool a section of its envelope belongs to.
enum class ToolPart { Ball, Flute, Neck, Shank, Holder };

/// One solid of revolution in the tool's envelope, between two axial stations measured from the tip.
/// For the ball the radii are those of the sphere at the two stations (the section is spherical, not conical).
struct ToolSection {
  ToolPart part = ToolPart::Ball;
  double z_begin_mm = 0.0;   ///< lower station, from the tip [mm]
  double z_end_mm = 0.0;     ///< upper station [mm]
  double r_begin_mm = 0.0;   ///< radius at the lower station [mm]
  double r_end_mm = 0.0;     ///< radius at the upper station [mm]
  int holder_index = -1;     ///< index in Tool::holder for holder sections, else -1
};

/// Every problem with the tool: key = the field name ("radius_mm", "holder[1].length_mm"), no file.
std::vector<core::Diagnostic> validate(const Tool& tool);

/// Axial station of the circle where the taper cone touches the ball, from the tip [mm]: R (1 + sin tau).
double taper_tangent_height_mm(const Tool& tool);
/// Radius of the cutting part at an axial station from the tip [mm] (sphere, then cylinder or cone);
/// 0 below the tip, the flute-top radius above the flutes.
double cutting_radius_mm(const Tool& tool, double z_from_tip_mm);
/// Total length from the tip to the top of the holder [mm].
double overall_length_mm(const Tool& tool);
/// The envelope as stacked sections, tip first: ball, flute, neck, shank, holder pieces.
std::vector<ToolSection> envelope(const Tool& tool);

}  // namespace helicam::toolpath
