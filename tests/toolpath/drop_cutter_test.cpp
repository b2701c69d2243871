#include "helicam/toolpath/drop_cutter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "helicam/core/error.hpp"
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
    const auto c = drop_cutter(part, rho * std::cos(theta), rho * std::sin(theta), test::ball(R));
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
    const auto c = drop_cutter(part, 37.0 * std::cos(phi), 37.0 * std::sin(phi), test::ball(R));
    ASSERT_TRUE(c.has_value()) << i;
    const double reach = std::asin(R / 37.0);
    if (phi - reach < part.phi_begin_rad || phi + reach > part.phi_end_rad) continue;  // over the side: the reference test
    EXPECT_NEAR(test::exact_distance(part, c->center_mm), R, 1e-9) << i;
    ++dropped;
  }
  EXPECT_GT(dropped, 30);
}

TEST(DropCutter, BallOverACrestRestsOnTheCrestLine) {
  const auto part = test::cam(helicam::test::d2());
  for (const surface::EdgeLine& e : part.edges) {
    if (!e.convex) continue;
    const auto c = drop_cutter(part, 37.0 * std::cos(e.phi_rad), 37.0 * std::sin(e.phi_rad), test::ball(3.0));
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(c->on_edge);
    EXPECT_NEAR(c->center_mm.z(), e.z_mm + 3.0, 1e-12);
    EXPECT_NEAR(c->r_mm, 37.0, 1e-12);
  }
}

TEST(DropCutter, EmptyOnlyWhereNoFlankIsUnderTheTool) {
  const auto part = test::cam(helicam::test::d2());
  EXPECT_TRUE(drop_cutter(part, 32.0, 0.0, test::ball(3.0)).has_value());  // hangs over the inner rim: rests on the face
  EXPECT_TRUE(drop_cutter(part, 0.0, 43.0, test::ball(3.0)).has_value());  // hangs over the outer rim
  EXPECT_FALSE(drop_cutter(part, 0.0, part.r_outer_mm + 3.001, test::ball(3.0)).has_value());  // beside the part
  EXPECT_FALSE(drop_cutter(part, part.r_inner_mm - 3.001, 0.0, test::ball(3.0)).has_value());  // in the bore
  Tool zero;
  zero.radius_mm = 0.0;
  EXPECT_THROW(drop_cutter(part, 33.0, 0.0, zero), core::InvalidInput);
  Tool bull;
  bull.shape = ToolShape::Bull;
  bull.radius_mm = 2.0;
  bull.corner_radius_mm = 2.0;  // that is a ball
  EXPECT_THROW(drop_cutter(part, 33.0, 0.0, bull), core::InvalidInput);
}

Tool end_mill(ToolShape shape, double R, double r = 0.0) {
  Tool t = test::ball(R);
  t.shape = shape;
  t.corner_radius_mm = r;
  return t;
}

/// The definition, computed without the closed forms, seams or the concavity of drop_cutter: every point of the
/// part's upward faces lies on a radial ruling at its angle, and the end's lower surface only rises with the
/// horizontal distance e from the axis (end_depth), so over the ruling at angle phi' the tool first touches at its
/// nearest point (the projection onto the segment). The height over phi' is sampled every 1e-5 rad over each flank
/// within the footprint and its best sample refined by golden-section search.
double reference_drop(const surface::PartFaces& part, double x, double y, const Tool& tool) {
  const double rho = std::hypot(x, y);
  const double theta = std::atan2(y, x);
  const double R = tool.radius_mm;
  const double window = R < rho ? std::asin(R / rho) + 1e-6 : core::pi;
  double best = -1e300;
  for (const surface::Flank& fl : part.flanks) {
    const surface::HelicoidFlank& f = fl.surface;
    if (f.outward != 1) continue;
    const auto height = [&](double phi) {
      const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
      const double t = std::clamp(x * u.x() + y * u.y(), f.domain.r_min_mm, f.domain.r_max_mm);
      const double e = std::hypot(x - t * u.x(), y - t * u.y());
      return f.z_at(phi) + end_depth_mm(tool, e);
    };
    for (const double turn : {-core::two_pi, 0.0, core::two_pi}) {
      const double lo = std::max(f.domain.phi_min_rad, theta + turn - window);
      const double hi = std::min(f.domain.phi_max_rad, theta + turn + window);
      if (lo > hi) continue;
      const int n = std::max(2, static_cast<int>(std::ceil((hi - lo) / 1e-5)));
      double arg = lo, val = height(lo);
      for (int i = 1; i <= n; ++i) {
        const double phi = lo + (hi - lo) * i / n;
        const double h = height(phi);
        if (h > val) {
          val = h;
          arg = phi;
        }
      }
      if (!(val > -1e300)) continue;
      double a = std::max(lo, arg - (hi - lo) / n), b = std::min(hi, arg + (hi - lo) / n);
      // Where the bracket leaves the footprint (height -inf), its end is moved to the footprint's edge by bisection.
      for (double* end : {&a, &b}) {
        if (std::isfinite(height(*end))) continue;
        double in = arg, out = *end;
        for (int it = 0; it < 100; ++it) {
          const double mid = 0.5 * (in + out);
          (std::isfinite(height(mid)) ? in : out) = mid;
        }
        *end = in;
      }
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      double ga = a, gb = b;
      for (int it = 0; it < 80; ++it) {
        const double c = gb - g * (gb - ga), d = ga + g * (gb - ga);
        if (height(c) >= height(d)) {
          gb = d;
        } else {
          ga = c;
        }
      }
      best = std::max({best, val, height(a), height(b), height(0.5 * (ga + gb))});
    }
  }
  return best;
}

/// Drops at random CL points over the whole face and beyond its rims (the tool hanging over the bore or the outer
/// cylinder) and compares each with the reference; checks the reported contact against the end's surface. Returns
/// how many contacts lie on a crest or root line.
int expect_reference(const surface::PartFaces& part, const Tool& tool, int samples, double rho_min, double rho_max,
                      double phi_min, double phi_max) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> radius(rho_min, rho_max);
  std::uniform_real_distribution<double> angle(phi_min, phi_max);
  int dropped = 0, edges = 0;
  for (int i = 0; i < samples; ++i) {
    const double rho = radius(rng), theta = angle(rng);
    const double x = rho * std::cos(theta), y = rho * std::sin(theta);
    const std::optional<DropContact> c = drop_cutter(part, x, y, tool);
    const double ref = reference_drop(part, x, y, tool);
    if (!(ref > -1e299)) {
      EXPECT_FALSE(c.has_value()) << "rho " << rho << " theta " << theta;
      continue;
    }
    if (!c) {
      ADD_FAILURE() << "no drop at rho " << rho << " theta " << theta;
      continue;
    }
    ++dropped;
    edges += c->on_edge ? 1 : 0;
    EXPECT_NEAR(c->center_mm.z(), ref, 1e-9) << shape_name(tool.shape) << " rho " << rho << " theta " << theta;
    const double e = std::hypot(c->contact_mm.x() - x, c->contact_mm.y() - y);
    EXPECT_LE(e, tool.radius_mm + 1e-12);
    // On the end's lower surface (a contact at the footprint's edge may lie a rounding error beyond R).
    EXPECT_NEAR(c->contact_mm.z(), c->center_mm.z() - end_depth_mm(tool, std::min(e, tool.radius_mm)), 1e-9);
    EXPECT_NEAR((part.flanks[c->flank].surface.point(c->r_mm, c->phi_rad) - c->contact_mm).norm(), 0.0, 1e-9);
  }
  EXPECT_GT(dropped, samples / 2);
  return edges;
}

TEST(DropCutter, EveryShapeOnTheCamMatchesTheReference) {
  const auto part = test::cam(helicam::test::d2());
  int edges = 0;
  for (const Tool& t : {test::ball(3.0), end_mill(ToolShape::Flat, 3.0), end_mill(ToolShape::Bull, 3.0, 1.0)}) {
    edges += expect_reference(part, t, 150, part.r_inner_mm - 2.5, part.r_outer_mm + 2.5, -core::pi, core::pi);
  }
  EXPECT_GT(edges, 0);  // some rest on a crest line
}

TEST(DropCutter, EveryShapeOnTheGearMatchesTheReference) {
  const auto part = test::gear(helicam::test::d2());
  for (const Tool& t : {test::ball(0.5), end_mill(ToolShape::Flat, 0.5), end_mill(ToolShape::Bull, 0.5, 0.2),
                        end_mill(ToolShape::Bull, 2.0, 0.5)}) {
    EXPECT_GT(expect_reference(part, t, 150, part.r_inner_mm - 0.4, part.r_outer_mm + 0.4, -core::pi, core::pi), 0);
  }
}

TEST(DropCutter, EveryShapeOnBothToothEndsMatchesTheReference) {
  for (const surface::ToothEnd end : {surface::ToothEnd::Front, surface::ToothEnd::Rear}) {
    const auto part = surface::tooth_end_faces(helicam::test::d2(), end);
    const double margin = 0.5 / part.r_inner_mm;
    for (const Tool& t : {test::ball(0.3), end_mill(ToolShape::Flat, 0.3), end_mill(ToolShape::Bull, 0.3, 0.1)}) {
      EXPECT_GT(expect_reference(part, t, 150, part.r_inner_mm - 0.2, part.r_outer_mm + 0.2, part.phi_begin_rad - margin,
                                 part.phi_end_rad + margin), 0);
    }
  }
}

TEST(DropCutter, AFlatOrBullCLPathAtConstantRadiusIsAHelixOverAFlank) {
  // A flank is invariant under the screw motion along it, so where the tool's footprint stays inside one flank's
  // rulings the drop height rises by exactly p per radian of theta: a roughing pass along it is one screw move.
  const auto part = test::cam(helicam::test::d2());
  for (const Tool& t : {end_mill(ToolShape::Flat, 1.0), end_mill(ToolShape::Bull, 1.0, 0.4), test::ball(1.0)}) {
    int checked = 0;
    for (const surface::Flank& fl : part.flanks) {
      const surface::HelicoidFlank& f = fl.surface;
      if (f.outward != 1) continue;
      const double rho = 0.5 * (f.domain.r_min_mm + f.domain.r_max_mm);
      const double reach = std::asin(t.radius_mm / rho);
      const double a = f.domain.phi_min_rad + reach + 1e-3, b = f.domain.phi_max_rad - reach - 1e-3;
      if (!(b > a)) continue;
      const auto c0 = drop_cutter(part, rho * std::cos(a), rho * std::sin(a), t);
      const auto c1 = drop_cutter(part, rho * std::cos(b), rho * std::sin(b), t);
      ASSERT_TRUE(c0 && c1);
      if (c0->flank != c1->flank) continue;  // a neighbouring flank rises above this one's
      EXPECT_NEAR(c1->center_mm.z() - c0->center_mm.z(), f.pitch_mm_per_rad * (b - a), 1e-10) << shape_name(t.shape);
      ++checked;
    }
    EXPECT_GT(checked, 0) << shape_name(t.shape);
  }
}

}  // namespace
}  // namespace helicam::toolpath
