// Responses: fail with the worst event, trim (split the pass, link by retract and approach), retract.

#include "helicam/collision/response.hpp"

#include <gtest/gtest.h>

#include "collision_test_support.hpp"
#include "helicam/core/error.hpp"

namespace helicam::collision {
namespace {

using testing::d2_gear;
using testing::pose_on;
using Vec = Eigen::Vector3d;

constexpr double kR = 1.0;

toolpath::Tool ball_tool() { return toolpath::Tool{}; }

CheckOptions ball_only() {
  CheckOptions o;
  o.check_bodies = false;
  return o;
}

/// Five poses along a helix of a working flank, the middle one pushed 5 um into it; one pass.
toolpath::Toolpath gouging_pass() {
  const auto& g = d2_gear();
  const int f = testing::first_flank(g.part, drive::FlankKind::Working);
  const auto& d = g.part.flanks[static_cast<std::size_t>(f)].surface.domain;
  std::vector<toolpath::Pose> poses;
  for (int i = 0; i < 5; ++i) {
    const double phi = d.phi_min_rad + (d.phi_max_rad - d.phi_min_rad) * (0.3 + 0.0001 * i);
    poses.push_back(pose_on(g.part, f, 37.0, phi, kR, i == 2 ? -5e-3 : 0.0));
    poses.back().pass = 0;
  }
  toolpath::Toolpath p = testing::path_of(poses, kR);
  p.passes.push_back({toolpath::PassKind::Helix, 0, 4, f, 37.0, 0.0});
  return p;
}

TEST(Response, CleanPathIsOkForEveryResponse) {
  const auto& g = d2_gear();
  toolpath::Toolpath p = gouging_pass();
  p.poses[2] = pose_on(g.part, p.poses[2].flank, 37.0, p.poses[2].phi_rad, kR);
  for (ResponseKind k : {ResponseKind::Fail, ResponseKind::Trim, ResponseKind::Retract}) {
    ResponseOptions ro;
    ro.kind = k;
    const ResponseResult r = respond(*g.checker, p, ball_tool(), ball_only(), ro);
    EXPECT_TRUE(r.ok);
    EXPECT_TRUE(r.error.empty());
    EXPECT_EQ(r.path.poses.size(), p.poses.size());
  }
}

TEST(Response, FailReturnsTheWorstEventAsTheError) {
  const auto& g = d2_gear();
  const ResponseResult r = respond(*g.checker, gouging_pass(), ball_tool(), ball_only(), {});
  EXPECT_FALSE(r.ok);
  ASSERT_TRUE(r.report.worst_gouge.has_value());
  EXPECT_EQ(r.report.worst_gouge->pose, 2u);
  EXPECT_NE(r.error.find("gouge"), std::string::npos);
  EXPECT_NE(r.error.find("pose 2"), std::string::npos);
  EXPECT_EQ(r.path.poses.size(), 5u);
}

TEST(Response, TrimDropsThePoseSplitsThePassAndLinksAlongTheAxis) {
  const auto& g = d2_gear();
  ResponseOptions ro;
  ro.kind = ResponseKind::Trim;
  const ResponseResult r = respond(*g.checker, gouging_pass(), ball_tool(), ball_only(), ro);
  EXPECT_TRUE(r.ok) << (r.after.worst() ? describe(*r.after.worst()) : "");
  EXPECT_EQ(r.poses_dropped, 1u);
  EXPECT_EQ(r.links_added, 1u);
  ASSERT_EQ(r.path.poses.size(), 6u);  // 0 1 retract rapid 3 4
  EXPECT_EQ(r.path.moves.size(), 5u);
  EXPECT_EQ(r.path.poses[2].feed, toolpath::FeedKind::Retract);
  EXPECT_EQ(r.path.poses[3].feed, toolpath::FeedKind::Rapid);
  EXPECT_EQ(r.path.poses[4].feed, toolpath::FeedKind::Plunge);
  const double safe_z = g.checker->top_z_mm() + kR + ro.safe_margin_mm;
  EXPECT_NEAR(r.path.poses[2].center_mm.z(), safe_z, 1e-9);
  EXPECT_NEAR(r.path.poses[3].center_mm.z(), safe_z, 1e-9);
  // Retract along the tool axis: same x, y for an axis along +z.
  EXPECT_NEAR((r.path.poses[2].center_mm - r.path.poses[1].center_mm).head<2>().norm(), 0.0, 1e-12);
  ASSERT_EQ(r.path.passes.size(), 2u);
  EXPECT_EQ(r.path.passes[0].first_pose, 0u);
  EXPECT_EQ(r.path.passes[0].last_pose, 1u);
  EXPECT_EQ(r.path.passes[1].first_pose, 4u);
  EXPECT_EQ(r.path.passes[1].last_pose, 5u);
  EXPECT_EQ(r.path.poses[4].pass, 1);
  EXPECT_EQ(r.path.poses[2].pass, -1);
}

TEST(Response, RetractLiftsTheOffendingPoseByTheLeastThatClears) {
  const auto& g = d2_gear();
  ResponseOptions ro;
  ro.kind = ResponseKind::Retract;
  const toolpath::Toolpath in = gouging_pass();
  const ResponseResult r = respond(*g.checker, in, ball_tool(), ball_only(), ro);
  EXPECT_TRUE(r.ok) << (r.after.worst() ? describe(*r.after.worst()) : "");
  EXPECT_EQ(r.poses_lifted, 1u);
  ASSERT_EQ(r.path.poses.size(), 5u);
  const double lift = (r.path.poses[2].center_mm - in.poses[2].center_mm).norm();
  // Lifting along z by t raises the normal distance by t n_z: the least clearing lift is (5 - 0.5) um / n_z.
  const auto& s = g.part.flanks[static_cast<std::size_t>(in.poses[2].flank)].surface;
  const double nz = s.normal(37.0, in.poses[2].phi_rad).z();
  EXPECT_GE(lift, (5e-3 - 0.5e-3) / nz - 1e-9);
  EXPECT_LE(lift, (5e-3 - 0.5e-3) / nz + ro.lift_resolution_mm + 1e-9);
  EXPECT_TRUE(r.path.poses[2].flags & toolpath::kFlagNoContact);
}

TEST(Response, BadResponseOptionsNameTheOption) {
  const auto& g = d2_gear();
  ResponseOptions ro;
  ro.safe_margin_mm = 0.0;
  try {
    (void)respond(*g.checker, gouging_pass(), ball_tool(), ball_only(), ro);
    FAIL();
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(e.diagnostics().at(0).key, "safe_margin_mm");
  }
  CheckOptions bad = ball_only();
  bad.gouge_tolerance_mm = 0.0;
  EXPECT_THROW(ToolClearance(*g.checker, ball_tool(), bad), core::InvalidInput);
}

}  // namespace
}  // namespace helicam::collision
