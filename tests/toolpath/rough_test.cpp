// plan_rough: layers from the blank to the target, rings riding max(floor, target) exactly to the chord tolerance,
// entries and steps that stay connected, options and parts refused with their keys.

#include "helicam/toolpath/rough.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "helicam/core/error.hpp"
#include "helicam/core/units.hpp"
#include "helicam/toolpath/drop_cutter.hpp"
#include "../support/rough.hpp"
#include "support.hpp"

namespace helicam::toolpath {
namespace {

Tool end_mill(ToolShape shape, double R, double r = 0.0) {
  Tool t = test::ball(R);
  t.shape = shape;
  t.corner_radius_mm = r;
  return t;
}

using helicam::test::blank_over;
using helicam::test::design_low;

struct Planned {
  surface::PartFaces part;
  Tool tool;
  RoughOptions options;
  surface::Stock stock;
  RoughPlan plan;
};

Planned rough_cam(const Tool& tool, double blank_above_mm = 1.0) {
  Planned p;
  p.part = test::cam(helicam::test::d2());
  p.tool = tool;
  p.options.stepdown_mm = 2.5;
  p.options.stock_to_leave_mm = 0.2;
  p.options.chord_tolerance_mm = 2e-3;
  p.stock = blank_over(p.part, blank_above_mm);
  p.plan = plan_rough(p.part, p.stock, p.tool, p.options);
  return p;
}

Planned rough_tooth(surface::ToothEnd end, const Tool& tool) {
  Planned p;
  // D2's wedges span 9 deg: the front end falls h = 6 mm from its tip to its sides, the rear end h U / z_E = 0.3 mm.
  p.part = surface::tooth_end_faces(helicam::test::d2(), end);
  p.tool = tool;
  p.options.stepdown_mm = end == surface::ToothEnd::Front ? 1.0 : 0.3;
  p.options.stock_to_leave_mm = 0.2;
  p.options.chord_tolerance_mm = 2e-3;
  p.stock = blank_over(p.part, 1.0);
  p.plan = plan_rough(p.part, p.stock, p.tool, p.options);
  return p;
}

/// The CL point's angle [rad].
double angle_of(const Pose& pose) { return std::atan2(pose.center_mm.y(), pose.center_mm.x()); }

TEST(Rough, LayersGoEvenlyFromTheBlankToTheTargetAndRingsCoverTheFace) {
  const Planned p = rough_cam(end_mill(ToolShape::Flat, 2.0));
  const std::vector<double>& layers = p.plan.layer_tip_z_mm;
  ASSERT_GE(layers.size(), 3u);
  const double top = p.stock.z_max_mm, low = design_low(p.part) + p.options.stock_to_leave_mm;
  EXPECT_NEAR(layers.back(), low, 1e-12);  // the last layer can touch the target everywhere
  double previous = top;
  for (const double f : layers) {
    EXPECT_LE(previous - f, p.options.stepdown_mm + 1e-12);
    EXPECT_NEAR(previous - f, (top - low) / static_cast<double>(layers.size()), 1e-9);
    previous = f;
  }
  const std::vector<double>& rings = p.plan.ring_radii_mm;
  EXPECT_NEAR(rings.front(), p.part.r_outer_mm, 1e-12);
  EXPECT_NEAR(rings.back(), p.part.r_inner_mm, 1e-12);
  for (std::size_t j = 1; j < rings.size(); ++j) EXPECT_LE(rings[j - 1] - rings[j], 0.4 * 4.0 + 1e-12);
  EXPECT_EQ(p.plan.stepover_mm, 0.4 * 4.0);
}

/// How many screw moves and end poses check_rides_floor_or_target saw.
struct Ridden {
  std::size_t screws = 0;
  std::size_t checked = 0;
};

/// Every pose and screw piece of a planned roughing (9 points along each screw): at its pass's CL radius with the
/// tool along +z, never below the target (the grown tool's drop) by more than the chord tolerance nor its tip below
/// the last floor; each end pose exactly on the target or on the floor above it (where the tool stands beside a
/// wedge, on the floor with no target under it); no pose repeated; a rapid start and a retract above the blank.
void check_rides_floor_or_target(const Planned& p, Ridden& seen) {
  const Toolpath& path = p.plan.path;
  const Tool grown = grown_tool(p.tool, p.options.stock_to_leave_mm);
  const double corner = corner_radius_of(p.tool);
  ASSERT_EQ(path.moves.size() + 1, path.poses.size());
  for (std::size_t i = 0; i + 1 < path.poses.size(); ++i) {
    const Pose& a = path.poses[i];
    const Pose& b = path.poses[i + 1];
    EXPECT_GT((b.center_mm - a.center_mm).norm(), 1e-9) << i;  // no repeated pose
    EXPECT_EQ(a.axis, Eigen::Vector3d::UnitZ());
    const auto* screw = std::get_if<ScrewMove>(&path.moves[i]);
    if (!screw) continue;
    ++seen.screws;
    const PassInfo& pass = path.passes[static_cast<std::size_t>(b.pass)];
    for (int k = 0; k <= 8; ++k) {
      const Pose q = screw_pose(a, *screw, screw->angle_rad * k / 8.0);
      EXPECT_NEAR(std::hypot(q.center_mm.x(), q.center_mm.y()), pass.r_mm, 1e-9);
      EXPECT_GE(q.center_mm.z() - corner, p.plan.layer_tip_z_mm.back() - 1e-9);
      const auto target = drop_cutter(p.part, q.center_mm.x(), q.center_mm.y(), grown);
      if (p.part.full_turn) {
        ASSERT_TRUE(target.has_value());
      }
      const Pose& end = k == 0 ? a : b;
      if (!target) {  // beside a wedge: on the floor
        if (k == 0 || k == 8) {
          EXPECT_TRUE(end.flags & kFlagNoContact) << i;
          ++seen.checked;
        }
        continue;
      }
      // Never below the target by more than the chord tolerance; on the target or the floor otherwise.
      EXPECT_GE(q.center_mm.z(), target->center_mm.z() - p.options.chord_tolerance_mm) << shape_name(p.tool.shape) << " " << i;
      if (k == 0 || k == 8) {  // a pose: exactly on the target, or on the floor above it
        const bool on_target = std::abs(end.center_mm.z() - target->center_mm.z()) < 1e-9;
        EXPECT_TRUE(on_target || ((end.flags & kFlagNoContact) && end.center_mm.z() > target->center_mm.z())) << i;
        ++seen.checked;
      }
    }
  }
  EXPECT_EQ(path.poses.front().feed, FeedKind::Rapid);
  EXPECT_GT(path.poses.front().center_mm.z() - corner, p.stock.z_max_mm);  // the first pose is above the blank
  EXPECT_EQ(path.poses.back().feed, FeedKind::Retract);
  EXPECT_GT(path.poses.back().center_mm.z() - corner, p.stock.z_max_mm);
}

TEST(Rough, EveryPoseAndEveryScrewPieceRidesTheFloorOrTheTargetWithinTheChordTolerance) {
  for (const Tool& t : {end_mill(ToolShape::Flat, 2.0), end_mill(ToolShape::Bull, 2.0, 0.5), test::ball(2.0)}) {
    Ridden seen;
    check_rides_floor_or_target(rough_cam(t), seen);
    EXPECT_GT(seen.screws, 100u);
    EXPECT_GT(seen.checked, 200u);
  }
}

TEST(Rough, ARingAboveTheTargetIsOneCircleAndAFlankIsOneHelix) {
  const Planned p = rough_cam(end_mill(ToolShape::Flat, 2.0), 3.0);
  const Toolpath& path = p.plan.path;
  // 3 mm of blank over the crests: the first layer's floor lies above the target everywhere, and its rings are whole
  // circles (one screw of 2 pi, pitch 0).
  ASSERT_GT(p.plan.layer_tip_z_mm.front(), surface::part_extent(p.part).z_max_mm + p.options.stock_to_leave_mm);
  std::size_t circles = 0, helices = 0;
  for (std::size_t i = 0; i < path.moves.size(); ++i) {
    const auto* screw = std::get_if<ScrewMove>(&path.moves[i]);
    if (!screw) continue;
    if (std::abs(screw->angle_rad - core::two_pi) < 1e-9 && screw->pitch_mm_per_rad == 0.0) ++circles;
    for (const surface::Flank& f : p.part.flanks) {
      if (std::abs(screw->pitch_mm_per_rad - f.surface.pitch_mm_per_rad) < 1e-9 && screw->angle_rad > 0.2) {
        ++helices;
        break;
      }
    }
  }
  EXPECT_GE(circles, p.plan.ring_radii_mm.size() - 1);
  EXPECT_GT(helices, 10u);  // long stretches riding one flank are one screw of its pitch
}

TEST(Rough, AToothEndIsCutInZigzagArcsThatRunBeyondItsSidesLayerByLayer) {
  for (const surface::ToothEnd end : {surface::ToothEnd::Front, surface::ToothEnd::Rear}) {
    const Planned p = rough_tooth(end, end_mill(ToolShape::Flat, 2.0));
    const RoughPlan& plan = p.plan;
    ASSERT_FALSE(p.part.full_turn);
    // The arcs reach R + side clearance beyond the sides at the inner radius (farther at larger radii).
    const double m = p.part.phi_begin_rad - plan.arc_begin_rad;
    EXPECT_NEAR(plan.arc_end_rad - p.part.phi_end_rad, m, 1e-12);
    EXPECT_NEAR(p.part.r_inner_mm * std::sin(m), 2.0 + p.options.side_clearance_mm, 1e-9);
    // Layers from the blank's top to the target's lowest point, at most a stepdown apart; rings over the face.
    const std::vector<double>& layers = plan.layer_tip_z_mm;
    ASSERT_GE(layers.size(), 4u);
    EXPECT_NEAR(layers.back(), design_low(p.part) + p.options.stock_to_leave_mm, 1e-9);
    double previous = p.stock.z_max_mm;
    for (const double f : layers) {
      EXPECT_LE(previous - f, p.options.stepdown_mm + 1e-12);
      previous = f;
    }
    EXPECT_NEAR(plan.ring_radii_mm.front(), p.part.r_outer_mm, 1e-12);
    EXPECT_NEAR(plan.ring_radii_mm.back(), p.part.r_inner_mm, 1e-12);
    // Passes in order: per layer its ramp's arcs on its first ring, then one arc per ring (outer first on even
    // layers); each arc runs from one end to the other, starting where the previous one ended (a zigzag).
    const std::size_t rings = plan.ring_radii_mm.size();
    ASSERT_EQ(plan.ramp_passes.size(), layers.size());
    std::size_t expected = 0;
    for (const int n : plan.ramp_passes) {
      EXPECT_GE(n, 1);
      expected += static_cast<std::size_t>(n) + rings;
    }
    const std::vector<PassInfo>& passes = plan.path.passes;
    ASSERT_EQ(passes.size(), expected);
    EXPECT_GT(std::accumulate(plan.ramp_passes.begin(), plan.ramp_passes.end(), 0), static_cast<int>(layers.size()));
    const double corner = corner_radius_of(p.tool);
    std::size_t next = 0;
    double floor_before = p.stock.z_max_mm + p.options.entry_clearance_mm;
    for (std::size_t k = 0; k < layers.size(); ++k) {
      const std::size_t n = static_cast<std::size_t>(plan.ramp_passes[k]);
      const double first_ring = k % 2 == 0 ? plan.ring_radii_mm.front() : plan.ring_radii_mm.back();
      // The ramp starts on the previous floor (the first above the blank) and ends on this layer's.
      EXPECT_NEAR(plan.path.poses[passes[next].first_pose].center_mm.z() - corner, floor_before, 1e-9) << k;
      EXPECT_NEAR(plan.path.poses[passes[next + n - 1].last_pose].center_mm.z() - corner, layers[k], 1e-9) << k;
      for (std::size_t q = 0; q < n + rings; ++q) {
        const PassInfo& pass = passes[next + q];
        const double ring = q < n ? first_ring
                                  : plan.ring_radii_mm[k % 2 == 0 ? q - n : rings - 1 - (q - n)];
        EXPECT_NEAR(pass.r_mm, ring, 1e-12) << k << " " << q;
        const double a0 = angle_of(plan.path.poses[pass.first_pose]);
        const double a1 = angle_of(plan.path.poses[pass.last_pose]);
        EXPECT_NEAR(std::abs(a1 - a0), plan.arc_end_rad - plan.arc_begin_rad, 1e-9) << k << " " << q;
        EXPECT_NEAR(std::min(a0, a1), plan.arc_begin_rad, 1e-9);
        if (next + q > 0) {  // from where the previous arc ended
          EXPECT_NEAR(a0, angle_of(plan.path.poses[passes[next + q - 1].last_pose]), 1e-9) << k << " " << q;
        }
      }
      next += n + rings;
      floor_before = layers[k];
    }
  }
}

TEST(Rough, EveryPoseAndEveryScrewPieceOfAToothEndRidesTheFloorOrTheTarget) {
  for (const surface::ToothEnd end : {surface::ToothEnd::Front, surface::ToothEnd::Rear}) {
    for (const Tool& t : {end_mill(ToolShape::Flat, 2.0), end_mill(ToolShape::Bull, 1.5, 0.5), test::ball(1.0)}) {
      Ridden seen;
      check_rides_floor_or_target(rough_tooth(end, t), seen);
      EXPECT_GT(seen.screws, 100u);
      EXPECT_GT(seen.checked, 200u);
    }
  }
}

TEST(Rough, AToothEndIsEnteredByBoundedRampsAndStepsOnlyBesideItsSides) {
  for (const surface::ToothEnd end : {surface::ToothEnd::Front, surface::ToothEnd::Rear}) {
    const Tool flat = end_mill(ToolShape::Flat, 2.0);
    const Planned p = rough_tooth(end, flat);
    const Toolpath& path = p.plan.path;
    const double slope = std::tan(p.options.ramp_angle_rad);
    std::size_t steps = 0, ramps = 0;
    for (std::size_t i = 0; i < path.moves.size(); ++i) {
      const Pose& a = path.poses[i];
      const Pose& b = path.poses[i + 1];
      if (const auto* screw = std::get_if<ScrewMove>(&path.moves[i])) {
        // Descending on the floor (not riding the target): a ramp, no steeper than the ramp angle along the CL path.
        if ((a.flags & kFlagNoContact) && (b.flags & kFlagNoContact) && b.center_mm.z() < a.center_mm.z() - 1e-12) {
          ++ramps;
          EXPECT_LE(std::abs(screw->pitch_mm_per_rad), std::hypot(a.center_mm.x(), a.center_mm.y()) * slope + 1e-12) << i;
        }
        continue;
      }
      if (i + 1 == path.moves.size()) {  // the retract: straight up
        EXPECT_GT(b.center_mm.z(), a.center_mm.z());
        EXPECT_LT((b.center_mm - a.center_mm).head<2>().norm(), 1e-12);
        continue;
      }
      // Every other straight move is a step between arcs: level, radial, with the tool wholly beside the wedge and
      // its blank (at least the side clearance from the side's radial line).
      ++steps;
      EXPECT_NEAR(b.center_mm.z(), a.center_mm.z(), 1e-12) << i;
      EXPECT_NEAR(angle_of(a), angle_of(b), 1e-12) << i;
      for (const Pose* pose : {&a, &b}) {
        const double theta = angle_of(*pose);
        const double beyond = theta > p.part.phi_end_rad ? theta - p.part.phi_end_rad : p.part.phi_begin_rad - theta;
        ASSERT_GT(beyond, 0.0) << i;
        EXPECT_GE(std::hypot(pose->center_mm.x(), pose->center_mm.y()) * std::sin(beyond),
                  flat.radius_mm + p.options.side_clearance_mm - 1e-9) << i;
      }
    }
    EXPECT_EQ(steps, p.plan.layer_tip_z_mm.size() * (p.plan.ring_radii_mm.size() - 1));
    EXPECT_GT(ramps, p.plan.layer_tip_z_mm.size());
  }
}

TEST(Rough, ARampSteeperThanItsAngleInOneRevolutionTakesMore) {
  Planned p;
  p.part = test::cam(helicam::test::d2());
  p.tool = end_mill(ToolShape::Flat, 2.0);
  p.options.stepdown_mm = 2.5;
  p.options.chord_tolerance_mm = 2e-3;
  p.options.ramp_angle_rad = 0.2 * core::degree;  // 2.5 mm over a turn at r 30 .. 45 mm is 0.5 .. 0.8 deg
  p.stock = blank_over(p.part, 1.0);
  p.plan = plan_rough(p.part, p.stock, p.tool, p.options);
  ASSERT_EQ(p.plan.ramp_passes.size(), p.plan.layer_tip_z_mm.size());
  for (const int n : p.plan.ramp_passes) EXPECT_GE(n, 3);
  const double slope = std::tan(p.options.ramp_angle_rad);
  std::size_t ramps = 0;
  for (std::size_t i = 0; i < p.plan.path.moves.size(); ++i) {
    const Pose& a = p.plan.path.poses[i];
    const Pose& b = p.plan.path.poses[i + 1];
    const auto* screw = std::get_if<ScrewMove>(&p.plan.path.moves[i]);
    if (!screw || !(a.flags & kFlagNoContact) || !(b.flags & kFlagNoContact) || !(b.center_mm.z() < a.center_mm.z())) {
      continue;
    }
    ++ramps;  // descending on its floor: no steeper than the ramp angle
    EXPECT_LE(std::abs(screw->pitch_mm_per_rad), std::hypot(a.center_mm.x(), a.center_mm.y()) * slope + 1e-12) << i;
  }
  EXPECT_GT(ramps, p.plan.layer_tip_z_mm.size());
  Ridden seen;
  check_rides_floor_or_target(p, seen);
  // The turns of a ramp join up: the only straight moves are the steps between rings and the retract.
  const auto linear = std::count_if(p.plan.path.moves.begin(), p.plan.path.moves.end(),
                                    [](const Move& m) { return std::holds_alternative<LinearMove>(m); });
  EXPECT_EQ(static_cast<std::size_t>(linear), p.plan.layer_tip_z_mm.size() * (p.plan.ring_radii_mm.size() - 1) + 1);
  EXPECT_EQ(p.plan.path.passes.size(),
            std::accumulate(p.plan.ramp_passes.begin(), p.plan.ramp_passes.end(), std::size_t{0}) +
                p.plan.layer_tip_z_mm.size() * p.plan.ring_radii_mm.size());
}

TEST(Rough, BadOptionsPartsAndBlanksAreRefusedWithTheirKeys) {
  const surface::PartFaces cam = test::cam(helicam::test::d2());
  const Tool flat = end_mill(ToolShape::Flat, 2.0);
  const surface::Stock stock = blank_over(cam, 1.0);
  const auto key_of = [&](const surface::PartFaces& part, const surface::Stock& s, const Tool& t, const RoughOptions& o) {
    try {
      plan_rough(part, s, t, o);
    } catch (const core::InvalidInput& e) {
      return e.diagnostics().front().key;
    }
    return std::string("accepted");
  };
  RoughOptions o;
  o.stepdown_mm = 0.0;
  EXPECT_EQ(key_of(cam, stock, flat, o), "rough.stepdown_mm");
  o = RoughOptions{};
  o.stepover_fraction = 1.5;
  EXPECT_EQ(key_of(cam, stock, flat, o), "rough.stepover_fraction");
  o = RoughOptions{};
  o.stock_to_leave_mm = -0.1;
  EXPECT_EQ(key_of(cam, stock, flat, o), "rough.stock_to_leave_mm");
  Tool bad = flat;
  bad.corner_radius_mm = 0.5;
  EXPECT_EQ(key_of(cam, stock, bad, RoughOptions{}), "tool.corner_radius_mm");
  o = RoughOptions{};
  o.ramp_angle_rad = 0.5 * core::pi;
  EXPECT_EQ(key_of(cam, stock, flat, o), "rough.ramp_angle_rad");
  o = RoughOptions{};
  o.side_clearance_mm = 0.0;
  EXPECT_EQ(key_of(cam, stock, flat, o), "rough.side_clearance_mm");
  // A tooth end is roughed; a tool that cannot pass beside its sides at its inner radius is refused.
  const surface::PartFaces tooth = surface::tooth_end_faces(helicam::test::d2(), surface::ToothEnd::Front);
  EXPECT_EQ(key_of(tooth, blank_over(tooth, 1.0), flat, RoughOptions{}), "accepted");
  EXPECT_EQ(key_of(tooth, blank_over(tooth, 1.0), end_mill(ToolShape::Flat, tooth.r_inner_mm), RoughOptions{}),
            "tool.radius_mm");
  surface::Stock low = stock;
  low.z_max_mm = design_low(cam) - 1.0;
  EXPECT_EQ(key_of(cam, low, flat, RoughOptions{}), "stock");
}

TEST(Rough, TheGrownToolKeepsTheCLPoint) {
  const Tool flat = end_mill(ToolShape::Flat, 2.0);
  const Tool g = grown_tool(flat, 0.2);
  EXPECT_EQ(g.shape, ToolShape::Bull);  // a flat end grown by s has a corner of s
  EXPECT_DOUBLE_EQ(g.radius_mm, 2.2);
  EXPECT_DOUBLE_EQ(corner_radius_of(g), 0.2);
  EXPECT_EQ(grown_tool(flat, 0.0).shape, ToolShape::Flat);
  const Tool bull = grown_tool(end_mill(ToolShape::Bull, 2.0, 0.5), 0.2);
  EXPECT_DOUBLE_EQ(corner_radius_of(bull), 0.7);
  EXPECT_DOUBLE_EQ(corner_radius_of(grown_tool(test::ball(2.0), 0.2)), 2.2);
  // The grown end's lower surface is the real end's offset by s: at every distance from the axis (within R) the
  // depth below the CL point grows by the offset of the profile.
  for (double e = 0.0; e <= 2.0; e += 0.05) {
    const double real = end_depth_mm(flat, e);
    const double grown = end_depth_mm(g, e);
    EXPECT_NEAR(grown, real + 0.2, 1e-12) << e;  // within the flat bottom, straight below
  }
}

}  // namespace
}  // namespace helicam::toolpath
