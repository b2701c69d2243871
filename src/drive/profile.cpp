#include "helicam/drive/profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace helicam::drive {

namespace {

/// phi reduced into [begin, begin + period) for a periodic profile; unchanged otherwise.
double reduce(const AngularProfile& p, double phi) {
  if (p.period_rad <= 0.0) return phi;
  const double begin = p.phi_begin_rad();
  double t = phi - std::floor((phi - begin) / p.period_rad) * p.period_rad;
  if (t >= begin + p.period_rad) t -= p.period_rad;  // floor rounding at the upper edge
  return std::max(t, begin);
}

/// Keeps the part of a non-periodic profile inside [a, b].
AngularProfile clipped(const AngularProfile& p, double a, double b) {
  AngularProfile out;
  for (const auto& s : p.segments) {
    const double lo = std::max(a, s.phi_begin_rad);
    const double hi = std::min(b, s.phi_end_rad);
    if (hi <= lo) continue;
    out.segments.push_back({lo, hi, s.z_at(lo), s.pitch_mm_per_rad, s.kind});
  }
  return out;
}

/// A two-piece wedge on the window [-psi/2, psi/2] with its vertex at z = 0 and angle vertex_rad:
/// the left piece has pitch left_pitch and reaches the vertex, the right piece leaves it with right_pitch.
AngularProfile wedge(double psi, double vertex_rad, double left_pitch, FlankKind left_kind,
                     double right_pitch, FlankKind right_kind) {
  const double left = -0.5 * psi;
  const double right = 0.5 * psi;
  AngularProfile p;
  p.segments.push_back({left, vertex_rad, -left_pitch * (vertex_rad - left), left_pitch, left_kind});
  p.segments.push_back({vertex_rad, right, 0.0, right_pitch, right_kind});
  return p;
}

/// Splits every segment where it crosses z = level and replaces the parts on the cut side by lands.
AngularProfile truncated(const AngularProfile& p, double level, bool above) {
  const auto cut = [&](double z) { return above ? z > level : z < level; };
  AngularProfile out;
  out.period_rad = p.period_rad;
  const auto push = [&out](ProfileSegment s) {
    if (s.phi_end_rad <= s.phi_begin_rad) return;
    // Adjacent lands merge into one.
    if (s.kind == FlankKind::Land && !out.segments.empty() && out.segments.back().kind == FlankKind::Land) {
      out.segments.back().phi_end_rad = s.phi_end_rad;
      return;
    }
    out.segments.push_back(s);
  };
  for (const ProfileSegment& s : p.segments) {
    const double z0 = s.z_begin_mm;
    const double z1 = s.z_end_mm();
    if (cut(z0) == cut(z1) || s.pitch_mm_per_rad == 0.0) {
      if (cut(z0) || cut(z1)) {
        push({s.phi_begin_rad, s.phi_end_rad, level, 0.0, FlankKind::Land});
      } else {
        push(s);
      }
      continue;
    }
    const double phi_cross = s.phi_begin_rad + (level - z0) / s.pitch_mm_per_rad;
    const ProfileSegment first{s.phi_begin_rad, phi_cross, z0, s.pitch_mm_per_rad, s.kind};
    const ProfileSegment second{phi_cross, s.phi_end_rad, level, s.pitch_mm_per_rad, s.kind};
    const ProfileSegment land_first{s.phi_begin_rad, phi_cross, level, 0.0, FlankKind::Land};
    const ProfileSegment land_second{phi_cross, s.phi_end_rad, level, 0.0, FlankKind::Land};
    push(cut(z0) ? land_first : first);
    push(cut(z0) ? second : land_second);
  }
  return out;
}

}  // namespace

AngularProfile truncated_above(const AngularProfile& profile, double z_max_mm) {
  return truncated(profile, z_max_mm, true);
}

AngularProfile truncated_below(const AngularProfile& profile, double z_min_mm) {
  return truncated(profile, z_min_mm, false);
}

std::size_t AngularProfile::segment_index(double phi_rad) const {
  const double t = reduce(*this, phi_rad);
  if (period_rad <= 0.0 && (t < phi_begin_rad() || t > phi_end_rad())) {
    throw std::out_of_range("angle outside a non-periodic profile");
  }
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    if (t < segments[i].phi_end_rad) return i;
  }
  return segments.size() - 1;
}

double AngularProfile::z_at(double phi_rad) const {
  return segments[segment_index(phi_rad)].z_at(reduce(*this, phi_rad));
}

void AngularProfile::breakpoints_in(double a_rad, double b_rad, std::vector<double>& out) const {
  if (period_rad <= 0.0) {
    for (const auto& s : segments) {
      if (s.phi_begin_rad >= a_rad && s.phi_begin_rad <= b_rad) out.push_back(s.phi_begin_rad);
    }
    if (phi_end_rad() >= a_rad && phi_end_rad() <= b_rad) out.push_back(phi_end_rad());
    return;
  }
  for (const auto& s : segments) {
    const double first = std::ceil((a_rad - s.phi_begin_rad) / period_rad);
    for (double m = first;; m += 1.0) {
      const double phi = s.phi_begin_rad + m * period_rad;
      if (phi > b_rad) break;
      out.push_back(phi);
    }
  }
}

GearHand mating_gear_hand(const DriveDesign& d) { return d.sigma > 0 ? GearHand::Standard : GearHand::Reversed; }

AngularProfile mirrored(const AngularProfile& p) {
  AngularProfile out;
  out.period_rad = p.period_rad;
  for (auto it = p.segments.rbegin(); it != p.segments.rend(); ++it) {
    out.segments.push_back({-it->phi_end_rad, -it->phi_begin_rad, it->z_end_mm(), -it->pitch_mm_per_rad, it->kind});
  }
  return out;
}

AngularProfile cam_profile(const DriveDesign& d) {
  const Pitches p = pitches(d);
  const double psi = wave_period_rad(d);
  AngularProfile out;
  out.period_rad = psi;
  out.segments.push_back({0.0, d.lambda * psi, 0.0, p.W1, FlankKind::Working});
  out.segments.push_back({d.lambda * psi, psi, d.h_mm, -p.W2, FlankKind::Return});
  return out;
}

AngularProfile gear_profile(const DriveDesign& d, GearHand hand) {
  const Pitches p = pitches(d);
  const double psi = tooth_period_rad(d);
  AngularProfile out;
  out.period_rad = psi;
  out.segments.push_back({0.0, d.lambda * psi, 0.0, p.E1, FlankKind::Working});
  out.segments.push_back({d.lambda * psi, psi, d.h_mm, -p.E2, FlankKind::Return});
  return hand == GearHand::Standard ? out : mirrored(out);
}

AngularProfile tooth_rear_profile(const DriveDesign& d) {
  // The rear end is a piece of the cam face turned upside down: it rests on the return flank with its
  // left piece and on the working flank with its right piece, vertex down.
  const Pitches p = pitches(d);
  const double psi = tooth_period_rad(d);
  const AngularProfile full = wedge(psi, (0.5 - d.lambda) * psi, -p.W2, FlankKind::Return, p.W1, FlankKind::Working);
  return clipped(full, -0.5 * d.tooth_width_rad, 0.5 * d.tooth_width_rad);
}

AngularProfile tooth_front_profile(const DriveDesign& d) {
  // Mirrored (consistent) form, MATH.md: z = -p_E1 (phi_f - phi) left of the tip, -p_E2 (phi - phi_f) right.
  const Pitches p = pitches(d);
  const double psi = tooth_period_rad(d);
  const AngularProfile mirrored_form =
      wedge(psi, (d.lambda - 0.5) * psi, p.E1, FlankKind::Working, -p.E2, FlankKind::Return);
  const AngularProfile full = d.hand == FrontHand::Mirrored ? mirrored_form : mirrored(mirrored_form);
  return clipped(full, -0.5 * d.tooth_width_rad, 0.5 * d.tooth_width_rad);
}

}  // namespace helicam::drive
