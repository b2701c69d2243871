#include "helicam/surface/part_faces.hpp"

#include <algorithm>
#include <cmath>

#include "helicam/core/units.hpp"

namespace helicam::surface {

namespace {

using drive::AngularProfile;

/// Copies of a periodic profile's period that make up the part's extent (1 when not periodic).
int copies(const PartFaces& part, const AngularProfile& profile) {
  if (profile.period_rad <= 0.0) return 1;
  return static_cast<int>(std::lround((part.phi_end_rad - part.phi_begin_rad) / profile.period_rad));
}

/// Adds the flanks and edges of one bound. Upper bounds have material below (outward +z), lower above.
void add_bound_faces(PartFaces& part, const AxialBound& bound, bool upper, ToothEnd end) {
  if (!bound.profile) return;
  const AngularProfile& p = *bound.profile;
  const int n = copies(part, p);
  const std::size_t per = p.segments.size();
  for (int c = 0; c < n; ++c) {
    const double shift = c * p.period_rad;
    for (std::size_t i = 0; i < per; ++i) {
      const drive::ProfileSegment& s = p.segments[i];
      HelicoidFlank f;
      f.pitch_mm_per_rad = s.pitch_mm_per_rad;
      f.phi0_rad = s.phi_begin_rad + shift;
      f.z0_mm = s.z_begin_mm + bound.z_mm;
      f.domain = {part.r_inner_mm, part.r_outer_mm, s.phi_begin_rad + shift, s.phi_end_rad + shift};
      f.outward = upper ? +1 : -1;
      part.flanks.push_back({f, s.kind, c, end});
      // The edge where this segment begins, if another flank ends there.
      const bool has_previous = i > 0 || p.period_rad > 0.0;
      if (!has_previous) continue;
      const drive::ProfileSegment& prev = p.segments[i > 0 ? i - 1 : per - 1];
      const bool convex = upper ? prev.pitch_mm_per_rad > s.pitch_mm_per_rad : prev.pitch_mm_per_rad < s.pitch_mm_per_rad;
      part.edges.push_back({s.phi_begin_rad + shift, s.z_begin_mm + bound.z_mm, part.r_inner_mm, part.r_outer_mm, convex});
    }
  }
}

/// Integral of a bound over the part's angular extent [mm rad].
double integral(const PartFaces& part, const AxialBound& bound) {
  double sum = bound.z_mm * (part.phi_end_rad - part.phi_begin_rad);
  if (!bound.profile) return sum;
  double one = 0.0;
  for (const auto& s : bound.profile->segments) {
    one += 0.5 * (s.z_begin_mm + s.z_end_mm()) * (s.phi_end_rad - s.phi_begin_rad);
  }
  return sum + copies(part, *bound.profile) * one;
}

PartFaces face_part(PartKind kind, const drive::DriveDesign& d, AngularProfile face, double base_mm) {
  PartFaces part;
  part.part = kind;
  part.r_inner_mm = d.R_f_mm;
  part.r_outer_mm = d.R_a_mm;
  part.full_turn = true;
  part.phi_begin_rad = face.phi_begin_rad();
  part.phi_end_rad = part.phi_begin_rad + core::two_pi;
  part.lower = {std::nullopt, -base_mm};
  part.upper = {std::move(face), 0.0};
  add_bound_faces(part, part.upper, true, ToothEnd::None);
  part.closing = {{ClosingKind::InnerCylinder, d.R_f_mm},
                  {ClosingKind::OuterCylinder, d.R_a_mm},
                  {ClosingKind::BottomPlane, -base_mm}};
  return part;
}

}  // namespace

PartFaces wave_generator_faces(const drive::DriveDesign& d, const PartBodyOptions& options) {
  return face_part(PartKind::WaveGenerator, d, drive::cam_profile(d), options.cam_base_mm);
}

PartFaces end_face_gear_faces(const drive::DriveDesign& d, const PartBodyOptions& options) {
  return face_part(PartKind::EndFaceGear, d, drive::gear_profile(d, drive::mating_gear_hand(d)), options.gear_base_mm);
}

double tooth_length_mm(const drive::DriveDesign& d, const PartBodyOptions& options) {
  const AngularProfile rear = drive::tooth_rear_profile(d);
  const AngularProfile front = drive::tooth_front_profile(d);
  double rear_height = 0.0;
  double front_depth = 0.0;
  for (const auto& s : rear.segments) rear_height = std::max({rear_height, s.z_begin_mm, s.z_end_mm()});
  for (const auto& s : front.segments) front_depth = std::max({front_depth, -s.z_begin_mm, -s.z_end_mm()});
  return rear_height + options.tooth_body_mm + front_depth;
}

PartFaces oscillating_tooth_faces(const drive::DriveDesign& d, const PartBodyOptions& options) {
  PartFaces part;
  part.part = PartKind::OscillatingTooth;
  part.r_inner_mm = d.R_f_mm;
  part.r_outer_mm = d.R_a_mm;
  part.full_turn = false;
  part.phi_begin_rad = -0.5 * d.tooth_width_rad;
  part.phi_end_rad = 0.5 * d.tooth_width_rad;
  part.lower = {drive::tooth_rear_profile(d), 0.0};
  part.upper = {drive::tooth_front_profile(d), tooth_length_mm(d, options)};
  add_bound_faces(part, part.lower, false, ToothEnd::Rear);
  add_bound_faces(part, part.upper, true, ToothEnd::Front);
  part.closing = {{ClosingKind::InnerCylinder, d.R_f_mm},
                  {ClosingKind::OuterCylinder, d.R_a_mm},
                  {ClosingKind::SidePlaneStart, part.phi_begin_rad},
                  {ClosingKind::SidePlaneEnd, part.phi_end_rad}};
  return part;
}

double volume_mm3(const PartFaces& part) {
  const double ring = 0.5 * (part.r_outer_mm * part.r_outer_mm - part.r_inner_mm * part.r_inner_mm);
  return ring * (integral(part, part.upper) - integral(part, part.lower));
}

}  // namespace helicam::surface
