#pragma once
// Shared helpers of the toolpath tests: the reference parts and exact distance checks.

#include <algorithm>
#include <cmath>

#include "../support/designs.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/toolpath/tool.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::toolpath::test {

inline surface::PartFaces cam(const drive::DriveDesign& d) { return surface::wave_generator_faces(d); }
inline surface::PartFaces gear(const drive::DriveDesign& d) { return surface::end_face_gear_faces(d); }

/// A ball end mill of radius R with a neck just under it and a shank of at least `min_shank_mm`.
inline Tool ball(double R, double min_shank_mm = 3.0) {
  Tool t;
  t.radius_mm = R;
  t.flute_length_mm = std::max(2.0 * R, 1.0);
  t.neck_radius_mm = 0.9 * R;
  t.shank_radius_mm = std::max(min_shank_mm, R);
  return t;
}

/// Smallest distance from q to the exact part flanks: exact closest points on every flank (edges included).
inline double exact_distance(const surface::PartFaces& part, const Eigen::Vector3d& q) {
  double best = 1e300;
  for (const surface::Flank& f : part.flanks) best = std::min(best, f.surface.closest_point(q).distance_mm);
  return best;
}

/// Smallest distance from q to a dense grid of exact surface points of the flanks near q (independent of
/// closest_point): grid spacing step_mm in r and in arc length.
inline double sampled_distance(const surface::PartFaces& part, const Eigen::Vector3d& q, double window_mm,
                               double step_mm) {
  const double rho = std::hypot(q.x(), q.y());
  const double phi_q = std::atan2(q.y(), q.x());
  double best = 1e300;
  for (const surface::Flank& f : part.flanks) {
    const surface::FlankDomain& d = f.surface.domain;
    const double r0 = std::max(d.r_min_mm, rho - window_mm);
    const double r1 = std::min(d.r_max_mm, rho + window_mm);
    if (r1 < r0) continue;
    const double dphi = window_mm / rho;
    for (const double turn : {-6.283185307179586, 0.0, 6.283185307179586}) {
      const double p0 = std::max(d.phi_min_rad, phi_q + turn - dphi);
      const double p1 = std::min(d.phi_max_rad, phi_q + turn + dphi);
      if (p1 < p0) continue;
      const int nr = std::max(1, static_cast<int>(std::ceil((r1 - r0) / step_mm)));
      const int np = std::max(1, static_cast<int>(std::ceil((p1 - p0) * rho / step_mm)));
      for (int i = 0; i <= nr; ++i) {
        for (int j = 0; j <= np; ++j) {
          const double r = r0 + (r1 - r0) * i / nr;
          const double phi = p0 + (p1 - p0) * j / np;
          best = std::min(best, (f.surface.point(r, phi) - q).norm());
        }
      }
    }
  }
  return best;
}

}  // namespace helicam::toolpath::test
