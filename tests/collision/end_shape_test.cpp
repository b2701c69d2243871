// check_pose / check_toolpath with flat and bull-nose ends: the drop is the exact contact, a pose below it gouges by
// the difference, a move that dips into a tooth between two clear poses is caught, tilted axes are refused.

#include <cmath>

#include <gtest/gtest.h>

#include "collision_test_support.hpp"
#include "helicam/collision/check_toolpath.hpp"
#include "helicam/core/error.hpp"
#include "helicam/core/units.hpp"
#include "helicam/toolpath/drop_cutter.hpp"
#include "helicam/toolpath/rough.hpp"

namespace helicam::collision {
namespace {

using testing::d2_gear;
using testing::path_of;
using toolpath::ToolPart;
using toolpath::ToolShape;
using Vec = Eigen::Vector3d;

toolpath::Tool end_mill(ToolShape shape, double R, double r = 0.0) {
  toolpath::Tool t;
  t.shape = shape;
  t.radius_mm = R;
  t.corner_radius_mm = r;
  t.flute_length_mm = 4.0;
  t.neck_radius_mm = 0.9 * R;
  t.shank_radius_mm = 3.0;
  return t;
}

std::vector<toolpath::Tool> flat_and_bull() {
  return {end_mill(ToolShape::Flat, 1.0), end_mill(ToolShape::Bull, 1.0, 0.3), end_mill(ToolShape::Bull, 0.5, 0.2)};
}

/// The tool's CL point dropped on the gear at (rho, theta), raised by `extra_mm`, axis +z.
toolpath::Pose dropped(const toolpath::Tool& t, double rho, double theta, double extra_mm = 0.0) {
  const auto c = toolpath::drop_cutter(d2_gear().part, rho * std::cos(theta), rho * std::sin(theta), t);
  EXPECT_TRUE(c.has_value());
  toolpath::Pose p;
  p.center_mm = c->center_mm + Vec(0.0, 0.0, extra_mm);
  p.contact_mm = c->contact_mm;
  p.axis = Vec::UnitZ();
  p.flank = c->flank;
  return p;
}

TEST(EndShapes, AtTheirDropFlatAndBullEndsAreClearWithTheirBodiesAndFiveMicronsLowerTheyGouge) {
  const auto& g = d2_gear();
  for (const toolpath::Tool& t : flat_and_bull()) {
    for (int k = 0; k < 12; ++k) {
      const double rho = 32.0 + 1.1 * k, theta = 0.0137 * k + 0.01;
      const toolpath::Pose at = dropped(t, rho, theta);
      const PositionCheck clear = check_pose(*g.checker, at, t);  // default options: every body checked
      EXPECT_TRUE(clear.events.empty()) << toolpath::shape_name(t.shape) << " " << k << ": "
                                        << (clear.events.empty() ? "" : describe(clear.events[0]));
      ASSERT_FALSE(clear.part_clearance.empty());
      EXPECT_EQ(clear.part_clearance[0].body, ToolPart::End);
      EXPECT_TRUE(clear.part_clearance[0].measured);
      EXPECT_NEAR(clear.part_clearance[0].min_clearance_mm, 0.0, 1e-12);
      // 0.4 um low is within the 0.5 um tolerance; 5 um low is a 5 um gouge at the contact.
      EXPECT_TRUE(check_pose(*g.checker, dropped(t, rho, theta, -0.4e-3), t).events.empty());
      const PositionCheck deep = check_pose(*g.checker, dropped(t, rho, theta, -5e-3), t);
      ASSERT_EQ(deep.events.size(), 1u) << toolpath::shape_name(t.shape) << " " << k;
      const GougeEvent& e = deep.events[0];
      EXPECT_EQ(e.kind, EventKind::Gouge);
      EXPECT_EQ(e.body, ToolPart::End);
      EXPECT_NEAR(e.depth_mm, 5e-3, 1e-9);
      EXPECT_EQ(e.face.kind, mesh::FaceKind::Flank);
      EXPECT_EQ(e.face.flank, at.flank);
      EXPECT_LT((e.location_mm - at.contact_mm).norm(), 1e-9);
    }
  }
}

TEST(EndShapes, AMoveThroughAToothBetweenTwoClearPosesIsAGougeOnTheMove) {
  // Two poses in neighbouring grooves, each resting on the gear at its drop; the straight move between them at the
  // lower one's height runs through the tooth between.
  const auto& g = d2_gear();
  const double period = core::two_pi / 40.0;
  for (const toolpath::Tool& t : flat_and_bull()) {
    toolpath::Pose a = dropped(t, 38.0, 0.3 * period);
    toolpath::Pose b = dropped(t, 38.0, 1.3 * period);
    const double z = std::max(a.center_mm.z(), b.center_mm.z());
    a.center_mm.z() = b.center_mm.z() = z;  // the higher one's drop: both poses clear
    CheckOptions o;
    o.check_bodies = false;
    o.motion_miss_mm = 5e-3;  // every point of the end moves at most 10 um between samples
    const GougeReport low = check_toolpath(*g.checker, path_of({a, b}, t.radius_mm), t, o);
    ASSERT_TRUE(low.worst_gouge.has_value()) << toolpath::shape_name(t.shape);
    EXPECT_TRUE(low.worst_gouge->on_move);
    EXPECT_GT(low.worst_gouge->depth_mm, 0.5);  // the tooth stands some mm above the grooves
    EXPECT_EQ(low.ball_sample_spacing_mm, 2.0 * o.motion_miss_mm);
    // Lifted above the crest between them (the drop at every sample is below), the same move is clean.
    double top = z;
    for (int k = 0; k <= 400; ++k) {
      const Vec c = a.center_mm + (b.center_mm - a.center_mm) * (k / 400.0);
      if (const auto d = toolpath::drop_cutter(g.part, c.x(), c.y(), t)) top = std::max(top, d->center_mm.z());
    }
    a.center_mm.z() = b.center_mm.z() = top + 0.05;
    const GougeReport high = check_toolpath(*g.checker, path_of({a, b}, t.radius_mm), t, o);
    EXPECT_TRUE(high.clean()) << (high.worst() ? describe(*high.worst()) : "");
  }
}

TEST(EndShapes, ATiltedFlatOrBullEndIsRefusedNamingThePose) {
  const auto& g = d2_gear();
  for (const toolpath::Tool& t : flat_and_bull()) {
    toolpath::Pose p = dropped(t, 37.0, 0.1, 0.5);
    toolpath::Pose tilted = p;
    tilted.axis = Vec(0.1, 0.0, 1.0).normalized();
    try {
      check_toolpath(*g.checker, path_of({p, tilted}, t.radius_mm), t);
      ADD_FAILURE() << "a tilted " << toolpath::shape_name(t.shape) << " end was checked";
    } catch (const core::InvalidInput& e) {
      ASSERT_FALSE(e.diagnostics().empty());
      EXPECT_EQ(e.diagnostics()[0].key, "tool.shape");
      EXPECT_NE(e.diagnostics()[0].message.find("pose 1"), std::string::npos) << e.diagnostics()[0].message;
    }
    EXPECT_THROW(check_pose(*g.checker, tilted, t), core::InvalidInput);
  }
  // A ball may tilt.
  toolpath::Tool ball = end_mill(ToolShape::Ball, 1.0);
  toolpath::Pose p = dropped(ball, 37.0, 0.1, 0.5);
  p.axis = Vec(0.1, 0.0, 1.0).normalized();
  EXPECT_NO_THROW(check_pose(*g.checker, p, ball));
}

}  // namespace
}  // namespace helicam::collision

namespace helicam::collision {
namespace {

TEST(EndShapes, ARoughingIsCleanAgainstTheDesignOffsetByItsStockToLeaveAndAPoseBelowItIsCaught) {
  const auto& g = d2_gear();
  const toolpath::Tool flat = end_mill(ToolShape::Flat, 1.0);
  const surface::PartExtent e = surface::part_extent(g.part);
  surface::Stock blank;
  blank.r_inner_mm = e.r_inner_mm;
  blank.r_outer_mm = e.r_outer_mm;
  blank.z_min_mm = e.z_min_mm;
  blank.z_max_mm = e.z_max_mm + 1.0;
  toolpath::RoughOptions ro;
  ro.stepdown_mm = 3.0;
  ro.stock_to_leave_mm = 0.2;
  ro.chord_tolerance_mm = 2e-3;
  const toolpath::RoughPlan plan = toolpath::plan_rough(g.part, blank, flat, ro);
  CheckOptions o;
  o.stock_to_leave_mm = ro.stock_to_leave_mm;
  o.gouge_tolerance_mm = ro.chord_tolerance_mm + 1e-3;
  o.motion_miss_mm = 0.02;
  const GougeReport clean = check_toolpath(*g.checker, plan.path, flat, o);
  EXPECT_TRUE(clean.clean()) << (clean.worst() ? describe(*clean.worst()) : "");
  EXPECT_GT(clean.motion_samples_checked, 10000u);
  // The same path checked against the design itself is clean too (it stays 0.2 mm above it)...
  CheckOptions design = o;
  design.stock_to_leave_mm = 0.0;
  EXPECT_TRUE(check_toolpath(*g.checker, plan.path, flat, design).clean());
  // ... and against the design offset by 50 um more than it leaves, it gouges: by 50 um normal to the face, read
  // along the axis (up to 1 / n_z as much on the steepest flank).
  CheckOptions more = o;
  more.stock_to_leave_mm = ro.stock_to_leave_mm + 0.05;
  const GougeReport deep = check_toolpath(*g.checker, plan.path, flat, more);
  ASSERT_TRUE(deep.worst_gouge.has_value());
  double n_z = 1.0;
  for (const surface::Flank& f : g.part.flanks) {
    n_z = std::min(n_z, g.part.r_inner_mm / std::hypot(g.part.r_inner_mm, f.surface.pitch_mm_per_rad));
  }
  EXPECT_GT(deep.worst_gouge->depth_mm, 0.05 - 2e-3);
  EXPECT_LT(deep.worst_gouge->depth_mm, 0.05 / n_z + 2e-3);
  // One pose of the last layer lowered by 10 um below the target is caught there.
  toolpath::Toolpath planted = plan.path;
  std::size_t k = planted.poses.size() - 5;
  while (planted.poses[k].flags & toolpath::kFlagNoContact) --k;
  planted.poses[k].center_mm.z() -= 0.01;
  const GougeReport caught = check_toolpath(*g.checker, planted, flat, o);
  ASSERT_TRUE(caught.worst_gouge.has_value());
  EXPECT_NEAR(caught.worst_gouge->depth_mm, 0.01, 2e-3);
}

}  // namespace
}  // namespace helicam::collision
