#pragma once
/// \file One flank patch: a right helicoid S(r, phi) = (r cos phi, r sin phi, z0 + p (phi - phi0)) over a
/// radial and angular domain. Point, derivatives, outward normal, curvatures, and the closest point.
/// Lengths in mm, angles in radians, in the frame of the part the flank belongs to.

#include <Eigen/Core>

namespace helicam::surface {

/// Parameter domain of a flank patch.
struct FlankDomain {
  double r_min_mm = 0.0;     ///< inner radius [mm]
  double r_max_mm = 0.0;     ///< outer radius [mm]
  double phi_min_rad = 0.0;  ///< start angle [rad]
  double phi_max_rad = 0.0;  ///< end angle [rad]
};

/// S and its partial derivatives at one parameter point.
struct FlankDerivatives {
  Eigen::Vector3d S, S_r, S_phi, S_rr, S_rphi, S_phiphi;
};

/// Principal curvatures with respect to the outward normal (convex > 0) and their unit directions.
struct FlankCurvature {
  double k1 = 0.0;              ///< larger principal curvature [1/mm], = |p| / W^2
  double k2 = 0.0;              ///< smaller principal curvature [1/mm], = -|p| / W^2
  Eigen::Vector3d d1, d2;       ///< unit principal directions, at 45 deg to the ruling
  double gaussian = 0.0;        ///< K = -p^2 / W^4 [1/mm^2]
  double mean = 0.0;            ///< H = 0 (a helicoid is a minimal surface)
};

/// Nearest point of the patch (domain edges included) to a query point.
struct FlankClosestPoint {
  double r_mm = 0.0;               ///< parameter of the foot point
  double phi_rad = 0.0;            ///< parameter of the foot point
  Eigen::Vector3d point;           ///< the foot point
  double distance_mm = 0.0;        ///< |query - point|
  double signed_distance_mm = 0.0; ///< (query - point) . n: > 0 on the outward (air) side
  bool on_boundary = false;        ///< the foot lies on the domain's edge
};

/// A right helicoid patch. The outward normal points out of the part's material.
struct HelicoidFlank {
  double pitch_mm_per_rad = 0.0;  ///< signed helical parameter p: z rises by p per radian of +phi
  double phi0_rad = 0.0;          ///< reference angle [rad]
  double z0_mm = 0.0;             ///< height at phi0 [mm]
  FlankDomain domain;             ///< where the patch is
  int outward = +1;               ///< +1: the outward normal has a +z component (material below); -1: material above

  double z_at(double phi_rad) const { return z0_mm + pitch_mm_per_rad * (phi_rad - phi0_rad); }
  Eigen::Vector3d point(double r_mm, double phi_rad) const;
  FlankDerivatives derivatives(double r_mm, double phi_rad) const;
  /// Unit outward normal: outward * (p sin phi, -p cos phi, r) / W, W = sqrt(r^2 + p^2).
  Eigen::Vector3d normal(double r_mm, double phi_rad) const;
  FlankCurvature curvature(double r_mm, double phi_rad) const;
  /// Global minimum of the distance over the whole patch, robust at its edges and corners.
  FlankClosestPoint closest_point(const Eigen::Vector3d& query) const;
};

}  // namespace helicam::surface
