#include "helicam/toolpath/drop_cutter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "helicam/core/units.hpp"
#include "support.hpp"

namespace helicam::toolpath {
namespace {

/// Drops at random points of the band the ball can reach without leaving it and checks each answer
/// against the exact closest points of every flank (an independent computation): the centre is at
/// distance R from the part, and 1e-7 mm lower it is not.
void expect_touching(const surface::PartFaces& part, double R, int samples) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(part.r_inner_mm + R, part.r_outer_mm - R);
  std::uniform_real_distribution<double> angle(-core::pi, core::pi);
  int edges = 0;
  for (int i = 0; i < samples; ++i) {
    const double rho = radius(rng);
    const double theta = angle(rng);
    const auto c = drop_ball(part, rho * std::cos(theta), rho * std::sin(theta), R);
    ASSERT_TRUE(c.has_value()) << "rho " << rho << " theta " << theta;
    EXPECT_NEAR(test::exact_distance(part, c->center_mm), R, 1e-9) << "rho " << rho << " theta " << theta;
    EXPECT_LT(test::exact_distance(part, c->center_mm - Eigen::Vector3d(0, 0, 1e-7)), R - 1e-8);
    EXPECT_NEAR((c->center_mm - c->contact_mm).norm(), R, 1e-9);
    EXPECT_LE(c->contact_mm.z(), c->center_mm.z());
    EXPECT_NEAR((part.flanks[c->flank].surface.point(c->r_mm, c->phi_rad) - c->contact_mm).norm(), 0.0, 1e-9);
    edges += c->on_edge ? 1 : 0;
  }
  EXPECT_GT(edges, 0);  // some balls rest on a crest line
  EXPECT_LT(edges, samples);
}

TEST(DropCutter, D2CamBallTouchesTheExactFaceFromAbove) {
  expect_touching(test::cam(helicam::test::d2()), 3.0, 400);
}

TEST(DropCutter, D2GearSteepFlanksAndNarrowRoots) {
  expect_touching(test::gear(helicam::test::d2()), 0.5, 400);
}

TEST(DropCutter, ToothFrontEndWithinItsAngularExtent) {
  const auto part = surface::tooth_end_faces(helicam::test::d2(), surface::ToothEnd::Front);
  ASSERT_FALSE(part.full_turn);
  const double R = 0.3;
  int dropped = 0;
  for (int i = 0; i <= 40; ++i) {
    const double phi = part.phi_begin_rad + (part.phi_end_rad - part.phi_begin_rad) * i / 40.0;
    const auto c = drop_ball(part, 37.0 * std::cos(phi), 37.0 * std::sin(phi), R);
    const double reach = std::asin(R / 37.0);
    if (phi - reach < part.phi_begin_rad || phi + reach > part.phi_end_rad) {
      EXPECT_FALSE(c.has_value()) << i;  // the ball would reach the side planes
      continue;
    }
    ASSERT_TRUE(c.has_value()) << i;
    EXPECT_NEAR(test::exact_distance(part, c->center_mm), R, 1e-9) << i;
    ++dropped;
  }
  EXPECT_GT(dropped, 30);
}

TEST(DropCutter, BallOverACrestRestsOnTheCrestLine) {
  const auto part = test::cam(helicam::test::d2());
  for (const surface::EdgeLine& e : part.edges) {
    if (!e.convex) continue;
    const auto c = drop_ball(part, 37.0 * std::cos(e.phi_rad), 37.0 * std::sin(e.phi_rad), 3.0);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(c->on_edge);
    EXPECT_NEAR(c->center_mm.z(), e.z_mm + 3.0, 1e-12);
    EXPECT_NEAR(c->r_mm, 37.0, 1e-12);
  }
}

TEST(DropCutter, EmptyWhereOtherFacesWouldCount) {
  const auto part = test::cam(helicam::test::d2());
  EXPECT_FALSE(drop_ball(part, 32.0, 0.0, 3.0).has_value());  // reaches the inner cylinder's rim
  EXPECT_FALSE(drop_ball(part, 0.0, 43.0, 3.0).has_value());  // reaches past the outer rim
  EXPECT_TRUE(drop_ball(part, 0.0, 42.0, 3.0).has_value());
  EXPECT_FALSE(drop_ball(part, 33.0, 0.0, 0.0).has_value());
}

}  // namespace
}  // namespace helicam::toolpath
