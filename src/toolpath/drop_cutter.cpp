#include "helicam/toolpath/drop_cutter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "helicam/core/error.hpp"
#include "helicam/core/unbounded.hpp"
#include "helicam/core/units.hpp"

namespace helicam::toolpath {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
/// Samples of g' on a piece where g is not known to be concave (file comment of the header).
constexpr int kSlopeSamples = 32;
/// Root and break-point resolution [rad].
constexpr double kAngleTolerance = 1e-15;

/// g(psi) - z(theta) of one flank's rulings (file comment of the header) for a CL point at distance rho from the
/// axis, and its slope; psi relative to theta.
struct Ruling {
  double p = 0.0;               ///< the flank's pitch [mm/rad]
  double rho = 0.0;             ///< the CL point's distance from the part axis [mm]
  double r_min = 0.0, r_max = 0.0;  ///< the rulings' radial extent [mm]
  double R = 0.0, r = 0.0;      ///< tool and corner radius [mm]

  double flat() const { return R - r; }
  /// Whether the nearest point of the ruling at psi is its inner (-1) or outer (+1) end, or inside it (0).
  int clamp_side(double psi) const {
    const double t = rho * std::cos(psi);
    return t < r_min ? -1 : (t > r_max ? 1 : 0);
  }
  double nearest_r(double psi) const { return std::clamp(rho * std::cos(psi), r_min, r_max); }
  double delta(double psi) const {
    const int side = clamp_side(psi);
    if (side == 0) return rho * std::abs(std::sin(psi));
    const double c = side < 0 ? r_min : r_max;
    return std::sqrt(std::max(0.0, rho * rho + c * c - 2.0 * rho * c * std::cos(psi)));
  }
  double depth(double d) const {
    if (d <= flat()) return r;
    if (d > R) {
      if (d > R * (1.0 + 1e-12)) return kNegInf;
      d = R;  // the footprint's edge (angle_of_delta(R)) a rounding error beyond it
    }
    const double u = d - flat();
    return std::sqrt(std::max(0.0, r * r - u * u));
  }
  double height(double psi) const { return p * psi + depth(delta(psi)); }
  /// g'(psi) (one-sided limits agree except at psi = 0 and at the footprint's edge, where it is infinite).
  double slope(double psi) const {
    const double d = delta(psi);
    if (d <= flat()) return p;
    const double u = d - flat();
    const double w = r * r - u * u;
    if (!(w > 0.0)) return psi > 0.0 ? -core::unbounded : core::unbounded;
    const double dk = -u / std::sqrt(w);
    const int side = clamp_side(psi);
    double dd = 0.0;
    if (side == 0) {
      dd = rho * std::cos(psi) * (psi < 0.0 ? -1.0 : 1.0);
    } else {
      const double c = side < 0 ? r_min : r_max;
      dd = d > 0.0 ? rho * c * std::sin(psi) / d : 0.0;
    }
    return p + dk * dd;
  }

  /// The angle in [0, pi] at which delta reaches d (delta grows with psi there); pi when it never does.
  double angle_of_delta(double d) const {
    if (d >= delta(core::pi)) return core::pi;
    if (d <= delta(0.0)) return 0.0;
    double lo = 0.0, hi = core::pi;
    // Closed forms per regime, kept when they land in their own regime; bisection otherwise (rounding at a seam).
    if (d <= rho) {
      const double psi = std::asin(d / rho);
      if (clamp_side(psi) == 0) return psi;
    }
    for (const double c : {r_min, r_max}) {
      if (!(c > 0.0) || !(rho > 0.0)) continue;
      const double cs = (rho * rho + c * c - d * d) / (2.0 * rho * c);
      if (std::abs(cs) > 1.0) continue;
      const double psi = std::acos(cs);
      if (clamp_side(psi) == (c == r_min ? -1 : 1)) return psi;
    }
    for (int it = 0; it < 200 && hi - lo > kAngleTolerance; ++it) {
      const double mid = 0.5 * (lo + hi);
      (delta(mid) < d ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

/// Root of the slope in [lo, hi] with slope(lo) > 0 > slope(hi): the Illinois variant of regula falsi, with
/// bisection where the slopes are infinite.
double slope_root(const Ruling& g, double lo, double hi) {
  double flo = g.slope(lo), fhi = g.slope(hi);
  int last = 0;
  for (int it = 0; it < 200 && hi - lo > kAngleTolerance; ++it) {
    double x = 0.5 * (lo + hi);
    if (std::isfinite(flo) && std::isfinite(fhi)) {
      x = (lo * fhi - hi * flo) / (fhi - flo);
      if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    }
    const double fx = g.slope(x);
    if (fx == 0.0) return x;
    if (fx > 0.0) {
      lo = x;
      flo = fx;
      if (last == 1 && std::isfinite(fhi)) fhi *= 0.5;
      last = 1;
    } else {
      hi = x;
      fhi = fx;
      if (last == -1 && std::isfinite(flo)) flo *= 0.5;
      last = -1;
    }
  }
  return 0.5 * (lo + hi);
}

/// The maximiser of g on [lo, hi], a piece of one side of psi = 0 on which g is smooth. `concave`: proven concave
/// there (file comment of the header), else the slope is sampled.
double maximise_piece(const Ruling& g, double lo, double hi, bool concave) {
  double best = lo;
  double best_g = g.height(lo);
  const auto consider = [&](double psi) {
    const double h = g.height(psi);
    if (h > best_g) {
      best_g = h;
      best = psi;
    }
  };
  consider(hi);
  if (!(hi > lo)) return best;
  if (concave) {
    if (g.slope(lo) > 0.0 && g.slope(hi) < 0.0) consider(slope_root(g, lo, hi));
    return best;
  }
  double a = lo, sa = g.slope(lo);
  for (int k = 1; k <= kSlopeSamples; ++k) {
    const double b = lo + (hi - lo) * k / kSlopeSamples;
    const double sb = g.slope(b);
    if (sa > 0.0 && sb < 0.0) consider(slope_root(g, a, b));
    a = b;
    sa = sb;
  }
  return best;
}

/// The maximiser of g over [lo, hi] (inside the footprint), split at 0 and at every seam where g is not smooth.
double maximise(const Ruling& g, double lo, double hi) {
  std::array<double, 8> cuts{};
  std::size_t n = 0;
  const auto seam = [&](double psi_abs) {
    for (const double s : {psi_abs, -psi_abs}) {
      if (s > lo && s < hi && n + 1 < cuts.size()) cuts[n++] = s;
    }
  };
  if (lo < 0.0 && hi > 0.0) cuts[n++] = 0.0;
  if (g.r > 0.0 && g.flat() > 0.0) seam(g.angle_of_delta(g.flat()));
  if (g.rho > 0.0) {
    for (const double c : {g.r_min, g.r_max}) {
      if (c < g.rho) seam(std::acos(c / g.rho));
    }
  }
  for (std::size_t i = 1; i < n; ++i) {  // insertion sort of at most 7 cuts
    for (std::size_t j = i; j > 0 && cuts[j - 1] > cuts[j]; --j) std::swap(cuts[j - 1], cuts[j]);
  }
  const bool near_axis = !(g.R < g.rho / std::sqrt(2.0));
  double best = lo;
  double best_g = g.height(lo);
  double a = lo;
  for (std::size_t i = 0; i <= n; ++i) {
    const double b = i < n ? cuts[i] : hi;
    const double mid = 0.5 * (a + b);
    const bool on_corner = g.delta(mid) > g.flat();
    const bool concave = !near_axis && g.clamp_side(mid) == 0;
    // On the flat bottom g is linear: its ends decide.
    const double psi = on_corner ? maximise_piece(g, a, b, concave) : (g.p > 0.0 ? b : a);
    for (const double x : {psi, a, b}) {
      const double h = g.height(x);
      if (h > best_g) {
        best_g = h;
        best = x;
      }
    }
    a = b;
  }
  return best;
}

}  // namespace

std::optional<DropContact> drop_cutter(const surface::PartFaces& part, double x, double y, const Tool& tool) {
  if (std::vector<core::Diagnostic> problems = validate_end(tool); !problems.empty()) {
    for (core::Diagnostic& d : problems) d.key = "tool." + d.key;
    throw core::InvalidInput(std::move(problems));
  }
  const double R = tool.radius_mm;
  const double rho = std::hypot(x, y);
  double theta = rho > 0.0 ? std::atan2(y, x) : 0.0;
  if (!part.full_turn) {
    const double mid = 0.5 * (part.phi_begin_rad + part.phi_end_rad);
    theta += core::two_pi * std::round((mid - theta) / core::two_pi);
  }

  std::optional<DropContact> best;
  double best_z = -core::unbounded;
  for (std::size_t k = 0; k < part.flanks.size(); ++k) {
    const surface::HelicoidFlank& f = part.flanks[k].surface;
    if (f.outward != 1) continue;
    const Ruling g{f.pitch_mm_per_rad, rho, f.domain.r_min_mm, f.domain.r_max_mm, R, corner_radius_of(tool)};
    const double reach = g.angle_of_delta(R);
    if (g.delta(0.0) > R) continue;  // even the nearest ruling is beyond the footprint
    const double a = f.domain.phi_min_rad - theta;
    const double b = f.domain.phi_max_rad - theta;
    const double turns0 = std::round(-0.5 * (a + b) / core::two_pi);
    for (const double turns : {turns0 - 1.0, turns0, turns0 + 1.0}) {
      if (!part.full_turn && turns != 0.0) continue;
      const double shift = core::two_pi * turns;
      const double lo = std::max(a + shift, -reach);
      const double hi = std::min(b + shift, reach);
      if (lo > hi) continue;
      const double psi = maximise(g, lo, hi);
      const double phi = theta + psi - shift;
      const double z = f.z_at(phi) + g.depth(g.delta(psi));
      if (!(z > best_z)) continue;
      best_z = z;
      const double r = g.nearest_r(psi);
      DropContact c;
      c.center_mm = {x, y, z};
      c.contact_mm = {r * std::cos(phi), r * std::sin(phi), f.z_at(phi)};
      c.flank = static_cast<int>(k);
      c.r_mm = r;
      c.phi_rad = phi;
      c.on_edge = (psi == lo && lo > -reach) || (psi == hi && hi < reach);
      best = c;
    }
  }
  return best;
}

}  // namespace helicam::toolpath
