#pragma once
/// \file The cutting tool: a ball, flat or bull-nose end mill (a ball optionally tapered) on a neck and shank,
/// held by a holder made of cylinder and cone segments. Plain data with documented defaults; lengths in mm,
/// angles in radians, axial positions measured from the tool tip along the tool axis.
///
/// Every shape is a disc of radius R - r (the flat bottom) grown by a ball of radius r, the corner radius: r = R
/// for a ball (the disc is a point), 0 < r < R for a bull nose (a torus corner), r = 0 for a flat end (no corner).
/// The CL point, the point a pose places (Pose::center_mm), is the disc's centre: on the axis, r above the tip
/// (the ball's centre; the flat end's tip).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "helicam/core/error.hpp"

namespace helicam::toolpath {

/// One holder piece: a cylinder (equal radii) or a cone frustum, stacked upward from the shank's top.
struct HolderSegment {
  double length_mm = 20.0;        ///< axial length [mm], > 0
  double radius_bottom_mm = 8.0;  ///< radius at the lower end (toward the tool tip) [mm], > 0
  double radius_top_mm = 8.0;     ///< radius at the upper end [mm], > 0
};

/// The shape of the tool's end (file comment).
enum class ToolShape {
  Ball,  ///< ball end mill: corner radius = R
  Flat,  ///< flat end mill: corner radius 0
  Bull,  ///< bull-nose (torus) end mill: corner radius Tool::corner_radius_mm, 0 < r < R
};

/// Name of a shape in job files and reports: "ball", "flat", "bull".
std::string shape_name(ToolShape shape);
/// The shape shape_name() gives this name; none for any other text.
std::optional<ToolShape> shape_named(std::string_view name);

/// An end mill. The cutting part above its end (the ball, or the flat end's corner) is a cylinder of radius R,
/// or, for a tapered ball mill, a cone tangent to the ball.
struct Tool {
  ToolShape shape = ToolShape::Ball;  ///< shape of the end
  double radius_mm = 1.0;             ///< tool radius R (ball radius; half the diameter) [mm], > 0
  double corner_radius_mm = 0.0;      ///< bull nose: corner radius r [mm], 0 < r < radius_mm; 0 for ball and flat (unused)
  double flute_length_mm = 6.0;       ///< cutting length from the tip along the axis [mm], >= the end's height (R for a ball, r for a bull, > 0 for a flat)
  double taper_angle_rad = 0.0;       ///< ball only: half-angle of the cutting cone tangent to the ball [rad], in [0, pi/4]; 0: cylindrical flutes
  double neck_radius_mm = 0.9;        ///< radius of the relieved neck above the flutes [mm], > 0, <= cutting radius at the flute top
  double neck_length_mm = 10.0;       ///< neck length above the flutes [mm], >= 0
  double shank_radius_mm = 3.0;       ///< shank radius [mm], >= neck_radius_mm
  double shank_length_mm = 30.0;      ///< visible shank length between neck and holder [mm], > 0
  std::vector<HolderSegment> holder = std::vector<HolderSegment>(1);  ///< holder pieces from the shank upward (default: one 20 x 8 mm cylinder); may be empty
};

/// Which part of the tool a section of its envelope belongs to. End: the ball, or the flat or bull end up to
/// the corner's top (a flat end's is empty).
enum class ToolPart { End, Flute, Neck, Shank, Holder };

/// One solid of revolution in the tool's envelope, between two axial stations measured from the tip.
/// For the end the radii are those of its surface at the two stations (spherical or toroidal, not conical).
struct ToolSection {
  ToolPart part = ToolPart::End;
  double z_begin_mm = 0.0;   ///< lower station, from the tip [mm]
  double z_end_mm = 0.0;     ///< upper station [mm]
  double r_begin_mm = 0.0;   ///< radius at the lower station [mm]
  double r_end_mm = 0.0;     ///< radius at the upper station [mm]
  int holder_index = -1;     ///< index in Tool::holder for holder sections, else -1
};

/// Every problem with the tool: key = the field name ("radius_mm", "holder[1].length_mm"), no file.
std::vector<core::Diagnostic> validate(const Tool& tool);
/// The problems of the end alone (shape, radius_mm, corner_radius_mm): what the drop and the cut need.
std::vector<core::Diagnostic> validate_end(const Tool& tool);

/// The corner radius r: R for a ball, 0 for a flat end, corner_radius_mm for a bull nose [mm]. The CL point is r
/// above the tip.
double corner_radius_of(const Tool& tool);
/// Height of the end's lowest point below the CL point at horizontal distance e from the axis (vertical axis)
/// [mm]: r for e <= R - r (the flat bottom), sqrt(r^2 - (e - R + r)^2) up to e = R; -infinity beyond R. The
/// end's lower surface is the CL height minus this (+infinity where the tool is not).
double end_depth_mm(const Tool& tool, double e_mm);
/// The tool grown by s >= 0, what clears the design offset by s exactly when the tool does: radius R + s, corner
/// r + s (a flat end grown by s > 0 is a bull nose of corner s), flutes s longer (its tip is s lower: the CL point and
/// the stations of neck, shank and holder stay where they are), neck, shank and holder unchanged.
Tool grown_tool(const Tool& tool, double s_mm);
/// Axial station of the circle where the taper cone touches the ball, from the tip [mm]: R (1 + sin tau).
double taper_tangent_height_mm(const Tool& tool);
/// Radius of the cutting part at an axial station from the tip [mm] (sphere or torus, then cylinder or cone);
/// 0 below the tip, R at the tip of a flat end, the flute-top radius above the flutes.
double cutting_radius_mm(const Tool& tool, double z_from_tip_mm);
/// Total length from the tip to the top of the holder [mm].
double overall_length_mm(const Tool& tool);
/// The envelope as stacked sections, tip first: ball, flute, neck, shank, holder pieces.
std::vector<ToolSection> envelope(const Tool& tool);

}  // namespace helicam::toolpath
