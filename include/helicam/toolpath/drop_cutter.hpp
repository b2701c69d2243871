#pragma once
/// \file The drop of an end mill (ball, flat or bull nose; tool axis +z, coming from above) onto the exact faces
/// of a part: for a point (x, y), the lowest height of the CL point (Tool: the centre of the end's disc, r above
/// the tip) on the vertical line through it at which the tool touches the part's upward faces. Exact, without a
/// mesh. Part frame, mm, rad.
///
/// The end's lower surface lies end_depth_mm(e) below the CL point at horizontal distance e from the axis: r on
/// the flat bottom (e <= R - r), the corner's quarter circle sqrt(r^2 - (e - R + r)^2) out to e = R. A flank
/// z(phi) = z0 + p (phi - phi0) is ruled by horizontal radial segments r in [r_min, r_max]; for a CL point at
/// distance rho from the axis and angle theta, the ruling at phi = theta + psi comes nearest to the tool axis at
/// r = clamp(rho cos psi, r_min, r_max), at horizontal distance delta(psi) (rho |sin psi| where unclamped), and the
/// end's depth only falls as e grows, so the highest CL point that touches that ruling is
///     g(psi) = z(theta + psi) + end_depth(delta(psi)),   delta(psi) <= R,
/// and the drop height on the flank is the maximum of g over the flank's angles in that reach. delta grows with
/// |psi| on either side of 0, so each side splits into pieces where g is smooth: at the clamps (rho cos psi =
/// r_min or r_max) and the corner's start (delta = R - r), all in closed form. On the flat bottom g is linear
/// (slope p). Where the ruling is unclamped and R < rho / sqrt 2, g is concave on the corner (for the ball:
/// sqrt(R^2 - rho^2 sin^2 psi), sin^2 convex; for a torus the same with (rho |sin psi| - R + r)^2), so its
/// maximum is the one root of g' inside the piece or the piece end nearer to it. On the other pieces (clamped at
/// the part's inner or outer rim, or a tool near the part's axis) g' is sampled at 32 points and every change of
/// sign from + to - is a candidate. Roots are solved by the Illinois method to 1e-15 rad. The drop height on the
/// part is the largest over its flanks; where the tool's footprint holds no point of an upward flank (it stands
/// beside the part), there is none.
///
/// The planner does not drop a ball (its poses are exact contacts on the flanks); the ball's drop is the exact
/// CL-point answer of the 3-axis task OpenCAMLib solves, which bench/cl_grid.cpp times against OpenCAMLib and
/// the collision tests use as their reference. The collision check measures a flat or bull end's depth by it.

#include <optional>

#include <Eigen/Core>

#include "helicam/surface/part_faces.hpp"
#include "helicam/toolpath/tool.hpp"

namespace helicam::toolpath {

/// Where the dropped tool touches the part.
struct DropContact {
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();   ///< the CL point (a ball's centre) [mm]
  Eigen::Vector3d contact_mm = Eigen::Vector3d::Zero();  ///< touched point of the exact face [mm]
  int flank = -1;        ///< index into PartFaces::flanks of the touched flank
  double r_mm = 0.0;     ///< contact parameter r on `flank` [mm]
  double phi_rad = 0.0;  ///< contact parameter phi on `flank` [rad]
  bool on_edge = false;  ///< the contact lies on an end line of the flank's domain (crest or root line)
};

/// The tool (its shape, radius and corner radius; the parts above its flutes do not matter) dropped along -z onto
/// the flanks whose outward normal points up (outward = +1) above (x_mm, y_mm), with every flank's radial and
/// angular extent (a tool hanging over the part's rim rests on what is under it). Empty when no point of such a
/// flank lies within the tool radius of the vertical line. Throws core::InvalidInput for an invalid end
/// (validate_end; keys "tool.<field>").
std::optional<DropContact> drop_cutter(const surface::PartFaces& part, double x_mm, double y_mm, const Tool& tool);

}  // namespace helicam::toolpath
