#include "exact_distance.hpp"

#include <algorithm>
#include <cmath>

#include "helicam/core/units.hpp"

namespace helicam::collision::detail {

namespace {

using Vec = Eigen::Vector3d;
using mesh::FaceKind;

/// phi reduced into [phi_begin, phi_begin + 2 pi).
double reduce_angle(double phi, double phi_begin) {
  return phi - core::two_pi * std::floor((phi - phi_begin) / core::two_pi);
}

/// A bound's height at phi, phi clamped into the extent of a part that is not a full turn.
double bound_z(const surface::PartFaces& part, const surface::AxialBound& bound, double phi) {
  if (!part.full_turn) phi = std::clamp(phi, part.phi_begin_rad, part.phi_end_rad);
  return bound.z_at(phi);
}

/// Closest point of the segment r in [r0, r1] on the ray of angle phi at height z.
Vec radial_segment_point(const Vec& q, double phi, double r0, double r1, double z) {
  const Vec e(std::cos(phi), std::sin(phi), 0.0);
  const double along = std::clamp(q.x() * e.x() + q.y() * e.y(), r0, r1);
  return Vec(along * e.x(), along * e.y(), z);
}

FaceDistance plane_distance(const surface::PartFaces& part, double z, double normal_z, const Vec& q) {
  FaceDistance out;
  out.valid = true;
  const double rho = std::hypot(q.x(), q.y());
  double phi = rho > 0.0 ? std::atan2(q.y(), q.x()) : part.phi_begin_rad;
  bool inside_angle = part.full_turn;
  if (!inside_angle) {
    phi = reduce_angle(phi, part.phi_begin_rad);
    inside_angle = phi <= part.phi_end_rad;
  }
  if (inside_angle) {
    const double r = std::clamp(rho, part.r_inner_mm, part.r_outer_mm);
    out.point_mm = Vec(r * std::cos(phi), r * std::sin(phi), z);
    out.interior = r == rho;
  } else {
    const Vec a = radial_segment_point(q, part.phi_begin_rad, part.r_inner_mm, part.r_outer_mm, z);
    const Vec b = radial_segment_point(q, part.phi_end_rad, part.r_inner_mm, part.r_outer_mm, z);
    out.point_mm = (q - a).squaredNorm() <= (q - b).squaredNorm() ? a : b;
    out.interior = false;
  }
  out.distance_mm = (q - out.point_mm).norm();
  out.signed_distance_mm = normal_z * (q.z() - z);
  return out;
}

FaceDistance cylinder_distance(const surface::PartFaces& part, double radius, bool inner, const Vec& q) {
  FaceDistance out;
  const double rho = std::hypot(q.x(), q.y());
  double phi = rho > 0.0 ? std::atan2(q.y(), q.x()) : part.phi_begin_rad;
  if (!part.full_turn) {
    phi = reduce_angle(phi, part.phi_begin_rad);
    if (phi > part.phi_end_rad) return out;  // nearest point on a side edge: the side planes cover it
  }
  const double z_lo = bound_z(part, part.lower, phi);
  const double z_hi = bound_z(part, part.upper, phi);
  if (q.z() < z_lo || q.z() > z_hi) return out;  // nearest point on a rim: flanks and planes cover it
  out.valid = true;
  out.interior = true;
  out.point_mm = Vec(radius * std::cos(phi), radius * std::sin(phi), q.z());
  out.distance_mm = std::abs(rho - radius);
  out.signed_distance_mm = inner ? radius - rho : rho - radius;
  return out;
}

FaceDistance side_distance(const surface::PartFaces& part, double phi, bool start, const Vec& q) {
  FaceDistance out;
  out.valid = true;
  const Vec e_r(std::cos(phi), std::sin(phi), 0.0);
  const Vec e_phi(-std::sin(phi), std::cos(phi), 0.0);
  const double along = q.dot(e_r);
  const double across = q.dot(e_phi);
  const double z_lo = bound_z(part, part.lower, phi);
  const double z_hi = bound_z(part, part.upper, phi);
  const double r = std::clamp(along, part.r_inner_mm, part.r_outer_mm);
  const double z = std::clamp(q.z(), z_lo, z_hi);
  out.interior = r == along && z == q.z();
  out.point_mm = r * e_r + Vec(0.0, 0.0, z);
  out.distance_mm = (q - out.point_mm).norm();
  out.signed_distance_mm = start ? -across : across;
  return out;
}

}  // namespace

FaceDistance exact_face_distance(const surface::PartFaces& part, const mesh::FaceRef& face, const Vec& q) {
  switch (face.kind) {
    case FaceKind::Flank: {
      const surface::FlankClosestPoint cp = part.flanks.at(static_cast<std::size_t>(face.flank)).surface.closest_point(q);
      FaceDistance out;
      out.valid = true;
      out.distance_mm = cp.distance_mm;
      out.signed_distance_mm = cp.signed_distance_mm;
      out.interior = !cp.on_boundary;
      out.point_mm = cp.point;
      return out;
    }
    case FaceKind::LowerPlane: return plane_distance(part, part.lower.z_mm, -1.0, q);
    case FaceKind::UpperPlane: return plane_distance(part, part.upper.z_mm, +1.0, q);
    case FaceKind::InnerCylinder: return cylinder_distance(part, part.r_inner_mm, true, q);
    case FaceKind::OuterCylinder: return cylinder_distance(part, part.r_outer_mm, false, q);
    case FaceKind::SideStart: return side_distance(part, part.phi_begin_rad, true, q);
    case FaceKind::SideEnd: return side_distance(part, part.phi_end_rad, false, q);
  }
  return {};
}

}  // namespace helicam::collision::detail
