#include "helicam/surface/helicoid_flank.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace helicam::surface {

Eigen::Vector3d HelicoidFlank::point(double r, double phi) const {
  return {r * std::cos(phi), r * std::sin(phi), z_at(phi)};
}

FlankDerivatives HelicoidFlank::derivatives(double r, double phi) const {
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  FlankDerivatives d;
  d.S = {r * c, r * s, z_at(phi)};
  d.S_r = {c, s, 0.0};
  d.S_phi = {-r * s, r * c, pitch_mm_per_rad};
  d.S_rr = Eigen::Vector3d::Zero();
  d.S_rphi = {-s, c, 0.0};
  d.S_phiphi = {-r * c, -r * s, 0.0};
  return d;
}

Eigen::Vector3d HelicoidFlank::normal(double r, double phi) const {
  const double p = pitch_mm_per_rad;
  const double w = std::hypot(r, p);
  return (outward / w) * Eigen::Vector3d(p * std::sin(phi), -p * std::cos(phi), r);
}

FlankCurvature HelicoidFlank::curvature(double r, double phi) const {
  const double p = pitch_mm_per_rad;
  const double w2 = r * r + p * p;
  const double w = std::sqrt(w2);
  // Second fundamental form with the outward normal: L = N = 0, M = -outward p / W; E = 1, F = 0, G = W^2.
  const double m = -outward * p / w;
  const Eigen::Vector3d e_r(std::cos(phi), std::sin(phi), 0.0);
  const Eigen::Vector3d e_phi = derivatives(r, phi).S_phi / w;
  const double s = m >= 0.0 ? 1.0 : -1.0;
  FlankCurvature k;
  k.k1 = std::abs(p) / w2;
  k.k2 = -k.k1;
  k.d1 = (e_r + s * e_phi) / std::sqrt(2.0);
  k.d2 = (e_r - s * e_phi) / std::sqrt(2.0);
  k.gaussian = -p * p / (w2 * w2);
  k.mean = 0.0;
  return k;
}

FlankClosestPoint HelicoidFlank::closest_point(const Eigen::Vector3d& q) const {
  const FlankDomain& dom = domain;
  // For a fixed phi the squared distance is a convex quadratic in r, minimised by the clamped projection.
  const auto r_star = [&](double phi) {
    return std::clamp(q.x() * std::cos(phi) + q.y() * std::sin(phi), dom.r_min_mm, dom.r_max_mm);
  };
  const auto g = [&](double phi) { return (point(r_star(phi), phi) - q).squaredNorm(); };
  // dg/dphi (envelope theorem: the r-derivative term vanishes whether r* is interior or clamped).
  const auto h = [&](double phi) {
    const double r = r_star(phi);
    return 2.0 * (point(r, phi) - q).dot(derivatives(r, phi).S_phi);
  };
  const auto dh = [&](double phi) {
    const double unclamped = q.x() * std::cos(phi) + q.y() * std::sin(phi);
    const double r = r_star(phi);
    const double dr = (unclamped > dom.r_min_mm && unclamped < dom.r_max_mm)
                          ? -q.x() * std::sin(phi) + q.y() * std::cos(phi)
                          : 0.0;
    const FlankDerivatives d = derivatives(r, phi);
    const Eigen::Vector3d dS = d.S_phi + d.S_r * dr;
    return 2.0 * (dS.dot(d.S_phi) + (d.S - q).dot(d.S_phiphi + d.S_rphi * dr));
  };

  // Coarse scan at <= 1 degree spacing, then refine around the best sample.
  const double span = dom.phi_max_rad - dom.phi_min_rad;
  const int n = std::max(8, static_cast<int>(std::ceil(span / 0.0174533)));
  int best = 0;
  double best_g = g(dom.phi_min_rad);
  for (int i = 1; i <= n; ++i) {
    const double gi = g(dom.phi_min_rad + span * i / n);
    if (gi < best_g) {
      best_g = gi;
      best = i;
    }
  }
  double lo = dom.phi_min_rad + span * std::max(best - 1, 0) / n;
  double hi = dom.phi_min_rad + span * std::min(best + 1, n) / n;
  double phi = dom.phi_min_rad + span * best / n;
  const double h_lo = h(lo);
  const double h_hi = h(hi);
  if (h_lo < 0.0 && h_hi > 0.0) {
    // Safeguarded Newton on dg/dphi = 0 inside the bracket.
    for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
      const double hv = h(phi);
      if (hv == 0.0) break;
      if (hv < 0.0) {
        lo = phi;
      } else {
        hi = phi;
      }
      const double slope = dh(phi);
      double next = slope > 0.0 ? phi - hv / slope : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - phi) < 1e-16 * std::max(1.0, std::abs(phi))) {
        phi = next;
        break;
      }
      phi = next;
    }
  } else {
    // No sign change: the minimum sits at a bracket end that is a domain edge (or at a kink); golden search.
    const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = lo;
    double b = hi;
    for (int it = 0; it < 200 && b - a > 1e-14; ++it) {
      const double x1 = b - ratio * (b - a);
      const double x2 = a + ratio * (b - a);
      if (g(x1) <= g(x2)) {
        b = x2;
      } else {
        a = x1;
      }
    }
    phi = 0.5 * (a + b);
    if (g(lo) <= g(phi)) phi = lo;
    if (g(hi) < g(phi)) phi = hi;
  }

  FlankClosestPoint out;
  out.phi_rad = phi;
  out.r_mm = r_star(phi);
  out.point = point(out.r_mm, phi);
  out.distance_mm = (q - out.point).norm();
  out.signed_distance_mm = (q - out.point).dot(normal(out.r_mm, phi));
  const double edge_tol = 1e-12;
  out.on_boundary = out.r_mm <= dom.r_min_mm + edge_tol || out.r_mm >= dom.r_max_mm - edge_tol ||
                    phi <= dom.phi_min_rad + edge_tol || phi >= dom.phi_max_rad - edge_tol;
  return out;
}

}  // namespace helicam::surface
