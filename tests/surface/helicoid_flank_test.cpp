#include "helicam/surface/helicoid_flank.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

namespace helicam::surface {
namespace {

/// Flanks of D2 (cam working, cam return, gear working, gear return) and a tooth rear flank (outward -z).
std::vector<HelicoidFlank> flanks() {
  return {
      {2.7284, 0.0, 0.0, {30.0, 45.0, 0.0, 2.199}, +1},
      {-6.3662, 2.199, 6.0, {30.0, 45.0, 2.199, 3.1416}, +1},
      {54.5674, 0.0, 0.0, {30.0, 45.0, 0.0, 0.11}, +1},
      {-127.324, 0.11, 6.0, {30.0, 45.0, 0.11, 0.157}, +1},
      {6.3662, -0.0785, 0.3, {30.0, 45.0, -0.0785, 0.0314}, -1},
  };
}

TEST(HelicoidFlank, DerivativesMatchFiniteDifferences) {
  const double e = 1e-5;
  for (const HelicoidFlank& f : flanks()) {
    for (const double r : {30.0, 37.0, 45.0}) {
      for (const double phi : {f.domain.phi_min_rad, 0.5 * (f.domain.phi_min_rad + f.domain.phi_max_rad)}) {
        const FlankDerivatives d = f.derivatives(r, phi);
        EXPECT_LT((d.S - f.point(r, phi)).norm(), 1e-14);
        const Eigen::Vector3d S_r = (f.point(r + e, phi) - f.point(r - e, phi)) / (2 * e);
        const Eigen::Vector3d S_phi = (f.point(r, phi + e) - f.point(r, phi - e)) / (2 * e);
        EXPECT_LT((S_r - d.S_r).norm(), 1e-8);
        EXPECT_LT((S_phi - d.S_phi).norm(), 1e-7);
        const auto dphi = [&](double rr, double pp) { return f.derivatives(rr, pp).S_phi; };
        const auto dr = [&](double rr, double pp) { return f.derivatives(rr, pp).S_r; };
        EXPECT_LT(((dr(r + e, phi) - dr(r - e, phi)) / (2 * e) - d.S_rr).norm(), 1e-8);
        EXPECT_LT(((dr(r, phi + e) - dr(r, phi - e)) / (2 * e) - d.S_rphi).norm(), 1e-8);
        EXPECT_LT(((dphi(r, phi + e) - dphi(r, phi - e)) / (2 * e) - d.S_phiphi).norm(), 1e-6);
      }
    }
  }
}

TEST(HelicoidFlank, NormalIsUnitOrthogonalAndOutward) {
  for (const HelicoidFlank& f : flanks()) {
    for (const double r : {30.0, 41.0}) {
      const double phi = f.domain.phi_max_rad;
      const Eigen::Vector3d n = f.normal(r, phi);
      const FlankDerivatives d = f.derivatives(r, phi);
      EXPECT_NEAR(n.norm(), 1.0, 1e-15);
      EXPECT_NEAR(n.dot(d.S_r), 0.0, 1e-14);
      EXPECT_NEAR(n.dot(d.S_phi), 0.0, 1e-12);
      EXPECT_GT(n.z() * f.outward, 0.0);
      // Its tilt from the axis is the lead angle: cos = r / W.
      EXPECT_NEAR(std::abs(n.z()), r / std::hypot(r, f.pitch_mm_per_rad), 1e-15);
    }
  }
}

/// Normal curvature along a unit tangent direction by a finite-difference second derivative of the
/// surface along the corresponding parameter line (a, b) per unit length.
double normal_curvature(const HelicoidFlank& f, double r, double phi, double a, double b) {
  const double e = 1e-4;
  const auto c = [&](double t) { return f.point(r + a * t, phi + b * t); };
  const Eigen::Vector3d d1 = (c(e) - c(-e)) / (2 * e);
  const Eigen::Vector3d d2 = (c(e) - 2 * c(0) + c(-e)) / (e * e);
  return -d2.dot(f.normal(r, phi)) / d1.squaredNorm() * -1.0;
}

TEST(HelicoidFlank, CurvaturesOfAMinimalSurface) {
  for (const HelicoidFlank& f : flanks()) {
    const double r = 36.0;
    const double phi = 0.5 * (f.domain.phi_min_rad + f.domain.phi_max_rad);
    const double p = f.pitch_mm_per_rad;
    const double w2 = r * r + p * p;
    const FlankCurvature k = f.curvature(r, phi);
    EXPECT_NEAR(k.gaussian, -p * p / (w2 * w2), 1e-18);
    EXPECT_NEAR(k.k1 * k.k2, k.gaussian, 1e-18);
    EXPECT_DOUBLE_EQ(k.mean, 0.0);
    EXPECT_NEAR(k.k1 + k.k2, 0.0, 1e-18);
    EXPECT_NEAR(k.d1.norm(), 1.0, 1e-15);
    EXPECT_NEAR(k.d1.dot(k.d2), 0.0, 1e-15);
    const Eigen::Vector3d n = f.normal(r, phi);
    EXPECT_NEAR(k.d1.dot(n), 0.0, 1e-14);
    // Along d1 the normal curvature is k1: d1 = (e_r + s e_phi)/sqrt2 -> parameter direction (1, s/W)/sqrt2.
    const FlankDerivatives d = f.derivatives(r, phi);
    const double w = std::sqrt(w2);
    const double s = k.d1.dot(d.S_phi / w) > 0 ? 1.0 : -1.0;
    EXPECT_NEAR(normal_curvature(f, r, phi, 1 / std::sqrt(2.0), s / (w * std::sqrt(2.0))), k.k1, 1e-6);
    EXPECT_NEAR(normal_curvature(f, r, phi, 1 / std::sqrt(2.0), -s / (w * std::sqrt(2.0))), k.k2, 1e-6);
    // Rulings and helices are asymptotic lines: zero normal curvature.
    EXPECT_NEAR(normal_curvature(f, r, phi, 1.0, 0.0), 0.0, 1e-7);
    EXPECT_NEAR(normal_curvature(f, r, phi, 0.0, 1.0 / w), 0.0, 1e-6);
    // Smallest principal radius W^2/p >= 2r.
    EXPECT_GE(1.0 / k.k1, 2.0 * r);
  }
}

TEST(HelicoidFlank, ClosestPointRecoversInteriorFeet) {
  std::mt19937 rng(7);
  for (const HelicoidFlank& f : flanks()) {
    const FlankDomain& dm = f.domain;
    std::uniform_real_distribution<double> ur(dm.r_min_mm + 0.5, dm.r_max_mm - 0.5);
    const double margin = 0.1 * (dm.phi_max_rad - dm.phi_min_rad);
    std::uniform_real_distribution<double> up(dm.phi_min_rad + margin, dm.phi_max_rad - margin);
    std::uniform_real_distribution<double> ud(-0.4, 0.4);
    for (int i = 0; i < 200; ++i) {
      const double r = ur(rng);
      const double phi = up(rng);
      const double dist = ud(rng);
      const Eigen::Vector3d q = f.point(r, phi) + dist * f.normal(r, phi);
      const FlankClosestPoint c = f.closest_point(q);
      EXPECT_NEAR(c.r_mm, r, 1e-9);
      EXPECT_NEAR(c.phi_rad, phi, 1e-11);
      EXPECT_NEAR(c.signed_distance_mm, dist, 1e-10);
      EXPECT_NEAR(c.distance_mm, std::abs(dist), 1e-10);
      EXPECT_FALSE(c.on_boundary);
    }
  }
}

TEST(HelicoidFlank, ClosestPointNearEdgesMatchesBruteForce) {
  std::mt19937 rng(11);
  for (const HelicoidFlank& f : flanks()) {
    const FlankDomain& dm = f.domain;
    const double span = dm.phi_max_rad - dm.phi_min_rad;
    std::uniform_real_distribution<double> ur(dm.r_min_mm - 3, dm.r_max_mm + 3);
    std::uniform_real_distribution<double> up(dm.phi_min_rad - 0.3 * span, dm.phi_max_rad + 0.3 * span);
    std::uniform_real_distribution<double> uz(-2, 8);
    for (int i = 0; i < 40; ++i) {
      const double rr = ur(rng);
      const double pp = up(rng);
      const Eigen::Vector3d q(rr * std::cos(pp), rr * std::sin(pp), uz(rng));
      const FlankClosestPoint c = f.closest_point(q);
      // Brute force: a grid, then zoomed grids around the best node; the result must be no worse.
      double best = INFINITY;
      double r0 = dm.r_min_mm, r1 = dm.r_max_mm, p0 = dm.phi_min_rad, p1 = dm.phi_max_rad;
      for (int level = 0; level < 12; ++level) {
        const int n = 40;
        double br = r0, bp = p0;
        for (int a = 0; a <= n; ++a) {
          for (int b = 0; b <= n; ++b) {
            const double r = r0 + (r1 - r0) * a / n;
            const double phi = p0 + (p1 - p0) * b / n;
            const double dist = (f.point(r, phi) - q).norm();
            if (dist < best) {
              best = dist;
              br = r;
              bp = phi;
            }
          }
        }
        const double hr = 2.0 * (r1 - r0) / n, hp = 2.0 * (p1 - p0) / n;
        r0 = std::max(dm.r_min_mm, br - hr);
        r1 = std::min(dm.r_max_mm, br + hr);
        p0 = std::max(dm.phi_min_rad, bp - hp);
        p1 = std::min(dm.phi_max_rad, bp + hp);
      }
      EXPECT_LE(c.distance_mm, best + 1e-12);
      // And locally optimal: no nearby parameter point inside the domain is nearer.
      for (const double dr : {-1e-4, 0.0, 1e-4}) {
        for (const double dp : {-1e-6, 0.0, 1e-6}) {
          const double r = std::clamp(c.r_mm + dr, dm.r_min_mm, dm.r_max_mm);
          const double phi = std::clamp(c.phi_rad + dp, dm.phi_min_rad, dm.phi_max_rad);
          EXPECT_GE((f.point(r, phi) - q).norm(), c.distance_mm - 1e-12);
        }
      }
      EXPECT_GE(c.r_mm, dm.r_min_mm);
      EXPECT_LE(c.r_mm, dm.r_max_mm);
      EXPECT_GE(c.phi_rad, dm.phi_min_rad);
      EXPECT_LE(c.phi_rad, dm.phi_max_rad);
    }
  }
}

TEST(HelicoidFlank, ZeroPitchIsAPlane) {
  const HelicoidFlank land{0.0, 0.0, 5.5, {30.0, 45.0, 0.0, 0.2}, +1};
  EXPECT_LT((land.normal(33.0, 0.1) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(land.curvature(33.0, 0.1).gaussian, 0.0);
  const FlankClosestPoint c = land.closest_point({33.0 * std::cos(0.1), 33.0 * std::sin(0.1), 6.0});
  EXPECT_NEAR(c.signed_distance_mm, 0.5, 1e-12);
}

}  // namespace
}  // namespace helicam::surface
