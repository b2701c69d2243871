#pragma once
/// \file The reference answer the 3-axis CL heights are compared with, derived apart from
/// toolpath::drop_cutter (ball): the highest of every way the ball (axis +z, radius R, centre above (x, y)) can touch
/// the exact upward faces,
///  - tangent inside a flank: the centre lies on the flank's offset surface S + R n, which is again a screw
///    surface (reachability.hpp): contact radius r from the centre's distance rho by Newton
///    (toolpath::contact_radius_for_offset_mm), contact angle theta - delta(r), centre height z(phi) + R r / W;
///  - resting on a crest or root line (a radial line at angle phi_e, height z_e): z_e + sqrt(R^2 - d^2), d the
///    horizontal distance of (x, y) from the line, where the foot lies on the line.
/// The drop height is the largest of these (the highest touching position is one of them); the lines' end points
/// and the rims are out of reach for rho in [r_inner + R, r_outer - R], the only centres it accepts.

#include <optional>

#include "helicam/surface/part_faces.hpp"

namespace helicam::bench {

/// Reference drop height of the ball centre above (x_mm, y_mm) [mm]; empty outside [r_inner + R, r_outer - R].
std::optional<double> reference_drop_z(const surface::PartFaces& part, double x_mm, double y_mm, double ball_radius_mm);

}  // namespace helicam::bench
