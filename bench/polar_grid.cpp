#include "polar_grid.hpp"

#include <cmath>

#include "helicam/core/units.hpp"

namespace helicam::bench {

std::vector<Eigen::Vector2d> polar_grid(const surface::PartFaces& part, double phi0, double phi1, double R, int rows,
                                        int columns) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(rows) * columns);
  const double r0 = part.r_inner_mm + R + 1e-6, r1 = part.r_outer_mm - R - 1e-6;
  for (int i = 0; i < rows; ++i) {
    const double r = r0 + (r1 - r0) * i / (rows - 1);
    const double reach = std::asin(R / r) + 1e-9;
    for (int j = 0; j < columns; ++j) {
      const int jj = i % 2 == 0 ? j : columns - 1 - j;
      const double phi = phi0 + reach + (phi1 - phi0 - 2.0 * reach) * jj / (columns - 1);
      out.emplace_back(r * std::cos(phi), r * std::sin(phi));
    }
  }
  return out;
}

Eigen::Vector2d cam_wave_sector(const surface::PartFaces& cam, int waves) {
  const surface::FlankDomain& d = cam.flanks.at(0).surface.domain;
  const double begin = 0.5 * (d.phi_min_rad + d.phi_max_rad);
  return {begin, begin + core::two_pi / waves};
}

}  // namespace helicam::bench
