#pragma once
/// \file The CL grid of the benchmarks: a polar raster over an angular sector of a part's radial band, in path
/// order, with the ball kept inside the band and the sector. Lengths in mm, angles in rad.

#include <vector>

#include <Eigen/Core>

#include "helicam/surface/part_faces.hpp"

namespace helicam::bench {

/// Rows at radii r_inner + R .. r_outer - R (1 nm inside, so the ball's footprint stays in the band), each row of
/// `columns` angles over [phi_begin, phi_end] shrunk by the ball's angular reach asin(R / r) at both ends (the ball
/// never leaves the sector), every other row reversed (zigzag). rows, columns >= 2.
std::vector<Eigen::Vector2d> polar_grid(const surface::PartFaces& part, double phi_begin_rad, double phi_end_rad,
                                        double ball_radius_mm, int rows, int columns);

/// The sector of one cam wave the benchmarks use: from the middle of the first working flank, one wave
/// (2 pi / U) on, so its crest, return flank and root lie inside. {begin, end} [rad].
Eigen::Vector2d cam_wave_sector(const surface::PartFaces& cam, int waves);

}  // namespace helicam::bench
