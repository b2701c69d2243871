#include "helicam/toolpath/tool.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "helicam/core/units.hpp"

namespace helicam::toolpath {

namespace {

using core::problem;
const auto num = core::format_number;

}  // namespace

double taper_tangent_height_mm(const Tool& t) { return t.radius_mm * (1.0 + std::sin(t.taper_angle_rad)); }

double cutting_radius_mm(const Tool& t, double z) {
  const double R = t.radius_mm;
  if (z <= 0.0) return 0.0;
  const double zc = std::min(z, t.flute_length_mm);
  const double zt = taper_tangent_height_mm(t);
  if (zc <= zt) {
    const double dz = R - zc;
    return std::sqrt(std::max(0.0, R * R - dz * dz));
  }
  return R * std::cos(t.taper_angle_rad) + (zc - zt) * std::tan(t.taper_angle_rad);
}

double overall_length_mm(const Tool& t) {
  double l = t.flute_length_mm + t.neck_length_mm + t.shank_length_mm;
  for (const HolderSegment& h : t.holder) l += h.length_mm;
  return l;
}

std::vector<ToolSection> envelope(const Tool& t) {
  std::vector<ToolSection> out;
  const double zt = std::min(taper_tangent_height_mm(t), t.flute_length_mm);
  out.push_back({ToolPart::Ball, 0.0, zt, 0.0, cutting_radius_mm(t, zt), -1});
  if (t.flute_length_mm > zt) {
    out.push_back({ToolPart::Flute, zt, t.flute_length_mm, cutting_radius_mm(t, zt), cutting_radius_mm(t, t.flute_length_mm), -1});
  }
  double z = t.flute_length_mm;
  if (t.neck_length_mm > 0.0) {
    out.push_back({ToolPart::Neck, z, z + t.neck_length_mm, t.neck_radius_mm, t.neck_radius_mm, -1});
    z += t.neck_length_mm;
  }
  out.push_back({ToolPart::Shank, z, z + t.shank_length_mm, t.shank_radius_mm, t.shank_radius_mm, -1});
  z += t.shank_length_mm;
  for (std::size_t i = 0; i < t.holder.size(); ++i) {
    const HolderSegment& h = t.holder[i];
    out.push_back({ToolPart::Holder, z, z + h.length_mm, h.radius_bottom_mm, h.radius_top_mm, static_cast<int>(i)});
    z += h.length_mm;
  }
  return out;
}

std::vector<core::Diagnostic> validate(const Tool& t) {
  std::vector<core::Diagnostic> out;
  const auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(t.radius_mm) || t.radius_mm <= 0.0) {
    out.push_back(problem("radius_mm", t.radius_mm, "the ball radius must be > 0 mm"));
    return out;  // everything else is measured against the radius
  }
  if (bad(t.taper_angle_rad) || t.taper_angle_rad < 0.0 || t.taper_angle_rad > core::pi / 4) {
    out.push_back(problem("taper_angle_rad", t.taper_angle_rad,
                          "the taper half-angle must be in [0, pi/4] rad (0: cylindrical flutes)"));
  }
  if (bad(t.flute_length_mm) || t.flute_length_mm < t.radius_mm) {
    out.push_back(problem("flute_length_mm", t.flute_length_mm,
                          "the flutes must cover at least the ball: flute_length_mm >= radius_mm = " + num(t.radius_mm)));
  }
  if (bad(t.neck_length_mm) || t.neck_length_mm < 0.0) {
    out.push_back(problem("neck_length_mm", t.neck_length_mm, "the neck length must be >= 0 mm"));
  }
  const double top = cutting_radius_mm(t, t.flute_length_mm);
  if (bad(t.neck_radius_mm) || t.neck_radius_mm <= 0.0) {
    out.push_back(problem("neck_radius_mm", t.neck_radius_mm, "the neck radius must be > 0 mm"));
  } else if (t.neck_length_mm > 0.0 && t.neck_radius_mm > top + 1e-12) {
    out.push_back(problem("neck_radius_mm", t.neck_radius_mm,
                          "the neck must not be wider than the cutting part at the flute top: neck_radius_mm <= " +
                              num(top) + (t.taper_angle_rad == 0.0 ? " (the ball radius)" : " (the taper cone)")));
  }
  if (bad(t.shank_radius_mm) || t.shank_radius_mm <= 0.0) {
    out.push_back(problem("shank_radius_mm", t.shank_radius_mm, "the shank radius must be > 0 mm"));
  } else if (t.neck_length_mm > 0.0 && t.shank_radius_mm < t.neck_radius_mm) {
    out.push_back(problem("shank_radius_mm", t.shank_radius_mm,
                          "the shank must not be thinner than the neck: shank_radius_mm >= neck_radius_mm = " +
                              num(t.neck_radius_mm)));
  }
  if (bad(t.shank_length_mm) || t.shank_length_mm <= 0.0) {
    out.push_back(problem("shank_length_mm", t.shank_length_mm, "the shank length must be > 0 mm"));
  }
  for (std::size_t i = 0; i < t.holder.size(); ++i) {
    const HolderSegment& h = t.holder[i];
    const std::string k = "holder[" + std::to_string(i) + "].";
    if (bad(h.length_mm) || h.length_mm <= 0.0) out.push_back(problem(k + "length_mm", h.length_mm, "must be > 0 mm"));
    if (bad(h.radius_bottom_mm) || h.radius_bottom_mm <= 0.0) {
      out.push_back(problem(k + "radius_bottom_mm", h.radius_bottom_mm, "must be > 0 mm"));
    }
    if (bad(h.radius_top_mm) || h.radius_top_mm <= 0.0) {
      out.push_back(problem(k + "radius_top_mm", h.radius_top_mm, "must be > 0 mm"));
    }
  }
  return out;
}

}  // namespace helicam::toolpath
