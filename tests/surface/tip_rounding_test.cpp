#include "helicam/surface/tip_rounding.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../support/designs.hpp"
#include "helicam/surface/part_faces.hpp"

namespace helicam::surface {
namespace {

/// Depth of the residual a ball of radius R leaves in the V of the theoretical tip at radius r, measured
/// against the tip profile given, in the section across the tip line with exact coordinates
/// u = r tan(phi - phi_t): the smallest (ball arc - tip) over the ball's contact range. The ball is found
/// numerically: the lowest circle of radius R touching both exact section curves of the sharp tip.
double clearance(const drive::AngularProfile& sharp, const drive::AngularProfile& tip, double phi_t, double r,
                 double R) {
  const auto section = [&](const drive::AngularProfile& p, double u) { return p.z_at(phi_t + std::atan(u / r)); };
  // Distance from a centre (uc, zc) to a sampled section curve of the sharp V, and where it is reached.
  double foot = 0.0;
  const auto dist = [&](double uc, double zc, double sign) {
    double best = INFINITY;
    const double reach = sign < 0 ? phi_t - sharp.phi_begin_rad() : sharp.phi_end_rad() - phi_t;
    const double u_max = std::min(3.0 * R, 0.999999 * r * std::tan(reach));
    for (int i = 0; i <= 1500; ++i) {
      const double u = sign * u_max * i / 1500;
      const double dd = std::hypot(u - uc, section(sharp, u) - zc);
      if (dd < best) {
        best = dd;
        foot = u;
      }
    }
    return best;
  };
  // For a centre height zc, find uc with equal distances; then lower zc until the distance is R.
  double z_lo = -20.0 * R, z_hi = 0.0, uc = 0.0;
  for (int it = 0; it < 60; ++it) {
    const double zc = 0.5 * (z_lo + z_hi);
    double a = -2.0 * R, b = 2.0 * R;
    for (int j = 0; j < 60; ++j) {
      const double m = 0.5 * (a + b);
      (dist(m, zc, -1) < dist(m, zc, +1) ? a : b) = m;
    }
    uc = 0.5 * (a + b);
    (dist(uc, zc, -1) > R ? z_lo : z_hi) = zc;
  }
  const double zc = 0.5 * (z_lo + z_hi);
  (void)dist(uc, zc, -1);
  const double u1 = foot;  // the ball's contact points: the residual lies between them
  (void)dist(uc, zc, +1);
  const double u2 = foot;
  double worst = INFINITY;
  for (int i = 0; i <= 800; ++i) {
    const double u = u1 + (u2 - u1) * i / 800;
    const double z_ball = zc + std::sqrt(std::max(0.0, R * R - (u - uc) * (u - uc)));
    worst = std::min(worst, z_ball - section(tip, u));
  }
  return worst;
}

TEST(TipRounding, ClearsTheBallResidualInEverySection) {
  const drive::DriveDesign d = test::d2();
  const drive::AngularProfile sharp = drive::tooth_front_profile(d);
  const double phi_t = sharp.segments[1].phi_begin_rad;
  for (const double R : {0.3, 0.5, 1.0}) {
    const TipRounding t = round_tip(sharp, d.R_f_mm, d.R_a_mm, R);
    EXPECT_GE(t.arc_radius_mm, R);
    EXPECT_GT(t.facets, 10);
    for (const double r : {30.0, 34.0, 37.5, 41.0, 45.0}) {
      EXPECT_GE(clearance(sharp, t.profile, phi_t, r, R), -2e-6) << "R " << R << " r " << r;
      EXPECT_LT(clearance(sharp, sharp, phi_t, r, R), -0.1 * R) << "a sharp tip pokes into the residual";
    }
    // Continuous, and never above the sharp tip.
    for (std::size_t i = 1; i < t.profile.segments.size(); ++i) {
      EXPECT_NEAR(t.profile.segments[i].z_begin_mm, t.profile.segments[i - 1].z_end_mm(), 1e-12);
    }
    for (int i = 0; i <= 2000; ++i) {
      const double phi = sharp.phi_begin_rad() + (sharp.phi_end_rad() - sharp.phi_begin_rad()) * i / 2000;
      EXPECT_LE(t.profile.z_at(phi), sharp.z_at(phi) + 1e-12);
    }
  }
}

TEST(TipRounding, TooLargeARadiusIsRejectedByThePartOptions) {
  const drive::DriveDesign d = test::d2();
  const double largest = max_tip_radius_mm(drive::tooth_front_profile(d), d.R_f_mm, d.R_a_mm);
  EXPECT_GT(largest, 1.0);
  EXPECT_THROW((void)round_tip(drive::tooth_front_profile(d), d.R_f_mm, d.R_a_mm, 1.01 * largest), std::invalid_argument);
  PartBodyOptions o;
  o.tooth_tip_radius_mm = 1.01 * largest;
  const auto problems = check_part_options(d, o);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "tooth_tip_radius_mm");
  o.tooth_tip_radius_mm = 0.5;
  EXPECT_TRUE(check_part_options(d, o).empty());
  const PartFaces tooth = oscillating_tooth_faces(d, o);
  EXPECT_GT(tooth.flanks.size(), 20u);
  EXPECT_LT(volume_mm3(tooth), volume_mm3(oscillating_tooth_faces(d)));
}

}  // namespace
}  // namespace helicam::surface
