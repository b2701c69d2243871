#include "cl_reference.hpp"

#include <algorithm>
#include <cmath>

#include "helicam/core/units.hpp"
#include "helicam/toolpath/reachability.hpp"

namespace helicam::bench {

std::optional<double> reference_drop_z(const surface::PartFaces& part, double x, double y, double R) {
  const double rho = std::hypot(x, y);
  if (rho - R < part.r_inner_mm || rho + R > part.r_outer_mm) return std::nullopt;
  const double theta = std::atan2(y, x);
  double best = -1e300;
  for (const surface::Flank& flank : part.flanks) {
    const surface::HelicoidFlank& f = flank.surface;
    if (f.outward != 1) continue;
    const double r = toolpath::contact_radius_for_offset_mm(f, rho, R);
    const double w = std::hypot(r, f.pitch_mm_per_rad);
    double phi = theta - std::atan2(-R * f.pitch_mm_per_rad / w, r);
    const double mid = 0.5 * (f.domain.phi_min_rad + f.domain.phi_max_rad);
    phi += core::two_pi * std::round((mid - phi) / core::two_pi);
    if (phi >= f.domain.phi_min_rad && phi <= f.domain.phi_max_rad && r >= f.domain.r_min_mm &&
        r <= f.domain.r_max_mm) {
      best = std::max(best, f.z_at(phi) + R * r / w);
    }
  }
  for (const surface::EdgeLine& e : part.edges) {
    const double foot = rho * std::cos(theta - e.phi_rad);
    const double d = rho * std::abs(std::sin(theta - e.phi_rad));
    if (foot >= e.r_min_mm && foot <= e.r_max_mm && d <= R) best = std::max(best, e.z_mm + std::sqrt(R * R - d * d));
  }
  return best;
}

}  // namespace helicam::bench
