#pragma once
/// \file The cells of a height field whose design point a ball can reach (toolpath reachability), where the
/// deviation report measures scallop and uncut area; outside it lies what the ball must leave in the roots.

#include <vector>

#include "helicam/surface/part_faces.hpp"
#include "helicam/verify/simulation.hpp"

namespace helicam::verify {

/// True for the cells on one of `flanks` with radius in [r_min, r_max] whose angle lies in the flank's
/// reachable band for a ball of radius R (band limits tabulated at 65 radii and interpolated linearly).
std::vector<bool> reachable_band(const HeightField& field, const surface::PartFaces& part, double ball_radius_mm,
                                 const std::vector<int>& flanks, double r_min_mm, double r_max_mm);

}  // namespace helicam::verify
