#pragma once
// What the roughing tests share: blanks over a part and the design's lowest point.

#include <algorithm>

#include "helicam/surface/part_faces.hpp"
#include "helicam/surface/stock.hpp"

namespace helicam::test {

/// An annulus blank over the part's radii (and its angular extent), `above_mm` over its highest point.
inline surface::Stock blank_over(const surface::PartFaces& part, double above_mm) {
  const surface::PartExtent e = surface::part_extent(part);
  surface::Stock s;
  s.r_inner_mm = e.r_inner_mm;
  s.r_outer_mm = e.r_outer_mm;
  s.z_min_mm = e.z_min_mm;
  s.z_max_mm = e.z_max_mm + above_mm;
  return s;
}

/// The design's lowest point, sampled on its upward flanks (101 angles each) [mm].
inline double design_low(const surface::PartFaces& part) {
  double low = 1e300;
  for (const surface::Flank& f : part.flanks) {
    if (f.surface.outward != 1) continue;
    for (int k = 0; k <= 100; ++k) {
      low = std::min(low, f.surface.z_at(f.surface.domain.phi_min_rad +
                                         (f.surface.domain.phi_max_rad - f.surface.domain.phi_min_rad) * k / 100.0));
    }
  }
  return low;
}

}  // namespace helicam::test
