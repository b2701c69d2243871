#include "helicam/toolpath/tool.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "helicam/core/units.hpp"

namespace helicam::toolpath {

namespace {

using core::problem;
const auto num = core::format_number;

}  // namespace

std::string shape_name(ToolShape shape) {
  switch (shape) {
    case ToolShape::Ball: return "ball";
    case ToolShape::Flat: return "flat";
    case ToolShape::Bull: return "bull";
  }
  return "ball";
}

std::optional<ToolShape> shape_named(std::string_view name) {
  for (const ToolShape s : {ToolShape::Ball, ToolShape::Flat, ToolShape::Bull}) {
    if (name == shape_name(s)) return s;
  }
  return std::nullopt;
}

double corner_radius_of(const Tool& t) {
  switch (t.shape) {
    case ToolShape::Ball: return t.radius_mm;
    case ToolShape::Flat: return 0.0;
    case ToolShape::Bull: return t.corner_radius_mm;
  }
  return t.radius_mm;
}

double end_depth_mm(const Tool& t, double e) {
  const double r = corner_radius_of(t);
  const double flat = t.radius_mm - r;
  if (e <= flat) return r;
  if (e > t.radius_mm) return -std::numeric_limits<double>::infinity();
  const double u = e - flat;
  return std::sqrt(std::max(0.0, r * r - u * u));
}

Tool grown_tool(const Tool& tool, double s) {
  Tool g = tool;
  g.radius_mm = tool.radius_mm + s;
  g.flute_length_mm = tool.flute_length_mm + s;
  if (tool.shape == ToolShape::Ball) return g;
  g.corner_radius_mm = corner_radius_of(tool) + s;
  g.shape = g.corner_radius_mm > 0.0 ? ToolShape::Bull : ToolShape::Flat;
  return g;
}

double taper_tangent_height_mm(const Tool& t) { return t.radius_mm * (1.0 + std::sin(t.taper_angle_rad)); }

double cutting_radius_mm(const Tool& t, double z) {
  const double R = t.radius_mm;
  if (z < 0.0 || (z == 0.0 && t.shape != ToolShape::Flat)) return 0.0;
  const double zc = std::min(z, t.flute_length_mm);
  if (t.shape != ToolShape::Ball) {
    const double r = corner_radius_of(t);
    if (zc >= r) return R;
    const double dz = r - zc;
    return R - r + std::sqrt(std::max(0.0, r * r - dz * dz));
  }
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
  const double zt = t.shape == ToolShape::Ball ? std::min(taper_tangent_height_mm(t), t.flute_length_mm)
                                               : std::min(corner_radius_of(t), t.flute_length_mm);
  out.push_back({ToolPart::End, 0.0, zt, cutting_radius_mm(t, 0.0), cutting_radius_mm(t, zt), -1});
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

std::vector<core::Diagnostic> validate_end(const Tool& t) {
  std::vector<core::Diagnostic> out;
  const auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(t.radius_mm) || t.radius_mm <= 0.0) {
    out.push_back(problem("radius_mm", t.radius_mm, "the tool radius must be > 0 mm"));
    return out;  // everything else is measured against the radius
  }
  if (t.shape == ToolShape::Bull) {
    if (bad(t.corner_radius_mm) || t.corner_radius_mm <= 0.0 || t.corner_radius_mm >= t.radius_mm) {
      out.push_back(problem("corner_radius_mm", t.corner_radius_mm,
                            "a bull nose's corner radius must be > 0 and < radius_mm = " + num(t.radius_mm) +
                                " (0: shape = \"flat\"; radius_mm: shape = \"ball\")"));
    }
  } else if (t.corner_radius_mm != 0.0) {
    out.push_back(problem("corner_radius_mm", t.corner_radius_mm,
                          "only a bull nose has a corner radius; a " + shape_name(t.shape) + " end's is " +
                              (t.shape == ToolShape::Ball ? "its radius" : "0") + ": leave it out or set shape = \"bull\""));
  }
  return out;
}

std::vector<core::Diagnostic> validate(const Tool& t) {
  std::vector<core::Diagnostic> out = validate_end(t);
  if (!out.empty()) return out;  // everything else is measured against the end
  const auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(t.taper_angle_rad) || t.taper_angle_rad < 0.0 || t.taper_angle_rad > core::pi / 4) {
    out.push_back(problem("taper_angle_rad", t.taper_angle_rad,
                          "the taper half-angle must be in [0, pi/4] rad (0: cylindrical flutes)"));
  } else if (t.shape != ToolShape::Ball && t.taper_angle_rad != 0.0) {
    out.push_back(problem("taper_angle_rad", t.taper_angle_rad,
                          "only a ball end mill can be tapered; a " + shape_name(t.shape) + " end has cylindrical flutes (0)"));
  }
  if (t.shape == ToolShape::Flat) {
    if (bad(t.flute_length_mm) || t.flute_length_mm <= 0.0) {
      out.push_back(problem("flute_length_mm", t.flute_length_mm, "the flute length must be > 0 mm"));
    }
  } else if (bad(t.flute_length_mm) || t.flute_length_mm < corner_radius_of(t)) {
    const bool ball = t.shape == ToolShape::Ball;
    out.push_back(problem("flute_length_mm", t.flute_length_mm,
                          std::string("the flutes must cover at least the ") + (ball ? "ball" : "corner") +
                              ": flute_length_mm >= " + (ball ? "radius_mm" : "corner_radius_mm") + " = " +
                              num(corner_radius_of(t))));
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
                              num(top) + (t.taper_angle_rad == 0.0 ? " (the tool radius)" : " (the taper cone)")));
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
