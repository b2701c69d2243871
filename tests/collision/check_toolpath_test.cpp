// check_toolpath / check_pose: exact ball gouges at poses, bounded sampling of the motion, options.

#include "helicam/collision/check_toolpath.hpp"

#include <atomic>

#include <cmath>

#include <gtest/gtest.h>

#include "collision_test_support.hpp"
#include "helicam/collision/response.hpp"
#include "helicam/core/error.hpp"

namespace helicam::collision {
namespace {

using testing::d2_gear;
using testing::path_of;
using testing::pose_on;
using toolpath::ToolPart;
using Vec = Eigen::Vector3d;

constexpr double kR = 1.0;

toolpath::Tool ball_tool(double R = kR) {
  toolpath::Tool t;
  t.radius_mm = R;
  t.flute_length_mm = std::max(t.flute_length_mm, R);
  t.neck_radius_mm = std::min(t.neck_radius_mm, R);
  return t;
}

CheckOptions ball_only() {
  CheckOptions o;
  o.check_bodies = false;
  return o;
}

struct FlankSpot {
  int flank;
  double r, phi;
};

FlankSpot mid_working_flank() {
  const auto& g = d2_gear();
  const int f = testing::first_flank(g.part, drive::FlankKind::Working);
  const auto& d = g.part.flanks[static_cast<std::size_t>(f)].surface.domain;
  return {f, 37.3, 0.5 * (d.phi_min_rad + d.phi_max_rad)};
}

TEST(CheckToolpath, APosePushedFiveMicronsIntoAFlankIsCaughtWithItsDepth) {
  const auto& g = d2_gear();
  const FlankSpot s = mid_working_flank();
  const toolpath::Toolpath path = path_of({pose_on(g.part, s.flank, s.r, s.phi, kR, -5e-3)}, kR);
  const GougeReport r = check_toolpath(*g.checker, path, ball_tool(), ball_only());
  ASSERT_EQ(r.events.size(), 1u);
  const GougeEvent& e = r.events[0];
  EXPECT_EQ(e.kind, EventKind::Gouge);
  EXPECT_EQ(e.body, ToolPart::End);
  EXPECT_EQ(e.pose, 0u);
  EXPECT_FALSE(e.on_move);
  EXPECT_NEAR(e.depth_mm, 5e-3, 1e-4);
  EXPECT_NEAR(e.depth_mm, 5e-3, 1e-9);  // exact, not the mesh's
  EXPECT_EQ(e.face.kind, mesh::FaceKind::Flank);
  EXPECT_EQ(e.face.flank, s.flank);
  EXPECT_LT((e.location_mm - path.poses[0].contact_mm).norm(), 1e-6);
  ASSERT_TRUE(r.worst_gouge.has_value());
  EXPECT_NEAR(r.worst_gouge->depth_mm, 5e-3, 1e-9);
  EXPECT_FALSE(r.clean());
  EXPECT_NE(describe(e).find("tool end at pose 0"), std::string::npos);
}

TEST(CheckToolpath, APoseClearingByOneMicronPassesAndSoDoesAnExactContact) {
  const auto& g = d2_gear();
  const FlankSpot s = mid_working_flank();
  for (double extra : {1e-3, 0.0, -0.4e-3}) {  // clear by 1 um, touching, 0.4 um inside (within 0.5 um)
    const toolpath::Toolpath path = path_of({pose_on(g.part, s.flank, s.r, s.phi, kR, extra)}, kR);
    const GougeReport r = check_toolpath(*g.checker, path, ball_tool(), ball_only());
    EXPECT_TRUE(r.clean()) << "extra " << extra << ": " << (r.worst() ? describe(*r.worst()) : "");
    ASSERT_EQ(r.part_clearance.size(), 1u);
    EXPECT_EQ(r.part_clearance[0].body, ToolPart::End);
    EXPECT_TRUE(r.part_clearance[0].measured);
    EXPECT_NEAR(r.part_clearance[0].min_clearance_mm, extra, 1e-9);
  }
  // Just beyond the tolerance is caught.
  const GougeReport r = check_toolpath(*g.checker, path_of({pose_on(g.part, s.flank, s.r, s.phi, kR, -0.6e-3)}, kR),
                                       ball_tool(), ball_only());
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].depth_mm, 0.6e-3, 1e-9);
}

TEST(CheckToolpath, ABallCentreDeepInsideTheMaterialIsAGouge) {
  const auto& g = d2_gear();
  toolpath::Pose p;
  p.center_mm = Vec(37.0, 0.2, -5.0);
  const GougeReport r = check_toolpath(*g.checker, path_of({p}, kR), ball_tool(), ball_only());
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_GT(r.events[0].depth_mm, kR + 4.0);
}

TEST(CheckToolpath, MotionBetweenTwoClearPosesThatDipsIntoTheCrestIsCaught) {
  // The two ends of the pivot arc round a crest point, each touching the crest at exactly R; the straight
  // move between them cuts the crest by the sagitta R (1 - cos(gamma / 2)), gamma the normals' turn.
  const auto& g = d2_gear();
  const toolpath::EdgeFlanks crest = testing::edge_of(g.part, true);
  ASSERT_GE(crest.left, 0);
  const double r = 38.0;
  const auto& L = g.part.flanks[static_cast<std::size_t>(crest.left)].surface;
  const auto& Rt = g.part.flanks[static_cast<std::size_t>(crest.right)].surface;
  const Vec crest_pt = Rt.point(r, crest.phi_rad);
  toolpath::Pose a, b;
  a.center_mm = crest_pt + kR * L.normal(r, crest.phi_rad);
  b.center_mm = crest_pt + kR * Rt.normal(r, crest.phi_rad);
  a.contact_mm = b.contact_mm = crest_pt;
  const double gamma = std::acos(L.normal(r, crest.phi_rad).dot(Rt.normal(r, crest.phi_rad)));
  const double sagitta = kR * (1.0 - std::cos(0.5 * gamma));
  const toolpath::Toolpath path = testing::path_of({a, b}, kR);
  CheckOptions o = ball_only();
  o.check_motion = false;
  EXPECT_TRUE(check_toolpath(*g.checker, path, ball_tool(), o).clean());
  const GougeReport rep = check_toolpath(*g.checker, path, ball_tool(), ball_only());
  ASSERT_EQ(rep.events.size(), 1u);
  const GougeEvent& e = rep.events[0];
  EXPECT_TRUE(e.on_move);
  EXPECT_EQ(e.pose, 0u);
  EXPECT_GT(e.move_parameter, 0.0);
  EXPECT_LT(e.move_parameter, 1.0);
  EXPECT_GT(rep.motion_samples_checked, 10u);
  EXPECT_GT(sagitta, 0.3);
  // Sampled: never deeper than the truth, and short of it by at most sqrt(d*^2 + s^2/4) - d* (d* = R - depth),
  // which is motion_miss_mm where the dip just reaches the tolerance and grows as the centre nears the surface.
  const double d_star = kR - sagitta;
  const double s = rep.ball_sample_spacing_mm;
  EXPECT_LE(e.depth_mm, sagitta + 1e-9);
  EXPECT_GE(e.depth_mm, sagitta - (std::sqrt(d_star * d_star + 0.25 * s * s) - d_star) - 1e-12);
  EXPECT_GE(e.depth_mm, sagitta - 3.0 * CheckOptions{}.motion_miss_mm);
  EXPECT_NEAR((e.location_mm - crest_pt).norm(), 0.0, 1e-6);
}

TEST(CheckToolpath, AnExactScrewAlongAFlankHelixIsClean) {
  const auto& g = d2_gear();
  const FlankSpot s = mid_working_flank();
  const auto& f = g.part.flanks[static_cast<std::size_t>(s.flank)].surface;
  const double span = f.domain.phi_max_rad - f.domain.phi_min_rad;  // the middle third: clear of both roots
  toolpath::Pose a = pose_on(g.part, s.flank, s.r, f.domain.phi_min_rad + span / 3.0, kR);
  const toolpath::ScrewMove screw{span / 3.0, f.pitch_mm_per_rad};
  toolpath::Toolpath path;
  path.ball_radius_mm = kR;
  path.poses = {a, toolpath::screw_pose(a, screw, screw.angle_rad)};
  path.moves = {screw};
  const GougeReport r = check_toolpath(*g.checker, path, ball_tool(), ball_only());
  EXPECT_TRUE(r.clean());
  const double length = std::abs(screw.angle_rad) * std::hypot(std::hypot(a.center_mm.x(), a.center_mm.y()), screw.pitch_mm_per_rad);
  EXPECT_GE(static_cast<double>(r.motion_samples_checked + 1), length / r.ball_sample_spacing_mm);
  EXPECT_NEAR(r.part_clearance[0].min_clearance_mm, 0.0, 1e-9);
}

TEST(CheckToolpath, SampleSpacingFollowsTheMissBound) {
  CheckOptions o;
  const double R = 0.3, t = o.gouge_tolerance_mm, m = o.motion_miss_mm;
  toolpath::Tool ball;
  ball.radius_mm = R;
  const double s = end_sample_spacing_mm(ball, o);
  EXPECT_NEAR(s, 2.0 * std::sqrt(m * (2.0 * (R - t) - m)), 1e-15);
  toolpath::Tool flat = ball;
  flat.shape = toolpath::ToolShape::Flat;
  EXPECT_EQ(end_sample_spacing_mm(flat, o), 2.0 * m);  // every point of the end, to first order
  // A ball whose centre is s/2 from the deepest point of a flat-bottomed dip of depth t + m just reaches t.
  const double d_star = R - t - m;
  EXPECT_NEAR(std::sqrt(d_star * d_star + 0.25 * s * s), R - t, 1e-12);
}

TEST(CheckToolpath, BadOptionsNameTheOption) {
  const auto& g = d2_gear();
  const toolpath::Toolpath path = path_of({toolpath::Pose{}}, kR);
  for (double bad : {0.0, -1e-3, std::nan("")}) {
    CheckOptions o;
    o.gouge_tolerance_mm = bad;
    try {
      (void)check_toolpath(*g.checker, path, ball_tool(), o);
      FAIL() << "expected InvalidInput for " << bad;
    } catch (const core::InvalidInput& e) {
      ASSERT_EQ(e.diagnostics().size(), 1u);
      EXPECT_EQ(e.diagnostics()[0].key, "gouge_tolerance_mm");
      EXPECT_NE(std::string(e.what()).find("gouge_tolerance_mm"), std::string::npos);
    }
  }
  CheckOptions o;
  o.motion_miss_mm = 0.0;
  o.clearance_mm = -1.0;
  try {
    (void)check_toolpath(*g.checker, path, ball_tool(), o);
    FAIL();
  } catch (const core::InvalidInput& e) {
    ASSERT_EQ(e.diagnostics().size(), 2u);
    EXPECT_EQ(e.diagnostics()[0].key, "clearance_mm");
    EXPECT_EQ(e.diagnostics()[1].key, "motion_miss_mm");
  }
  toolpath::Tool t = ball_tool();
  t.radius_mm = 0.0;
  try {
    (void)check_toolpath(*g.checker, path, t, {});
    FAIL();
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(e.diagnostics().at(0).key, "tool.radius_mm");
  }
  EXPECT_THROW((void)check_toolpath(*g.checker, path_of({toolpath::Pose{}}, 0.5), ball_tool(), {}), core::InvalidInput);
}

// Speed: poses checked per second on the D2 gear, ball + tool body, one thread. Prints only; no timing assert.
TEST(CheckToolpath, PosesOnEveryToothProvedByRotationReportAsTheFullCheck) {
  const auto& g = d2_gear();
  const toolpath::Tool tool = [] {
    toolpath::Tool t;
    t.radius_mm = 0.5;
    t.flute_length_mm = 1.5;
    t.neck_radius_mm = 0.45;
    t.neck_length_mm = 6.0;
    t.shank_radius_mm = 1.5;
    return t;
  }();
  std::vector<toolpath::Pose> poses;
  for (std::size_t f = 0; f < g.part.flanks.size() && poses.size() < 4000; ++f) {
    const auto& d = g.part.flanks[f].surface.domain;
    for (int i = 0; i < 50; ++i) {
      const double r = d.r_min_mm + 1.0 + (d.r_max_mm - d.r_min_mm - 2.0) * ((i * 7) % 50) / 49.0;
      const double phi = d.phi_min_rad + (d.phi_max_rad - d.phi_min_rad) * (0.1 + 0.8 * i / 49.0);
      poses.push_back(pose_on(g.part, static_cast<int>(f), r, phi, tool.radius_mm));
    }
  }
  CheckOptions o;
  o.check_motion = false;
  // The same poses on every tooth: most are proved by the part's rotation, and the report is the full check's.
  const GougeReport proved = check_toolpath(*g.checker, path_of(poses, tool.radius_mm), tool, o);
  o.prove_by_symmetry = false;
  const GougeReport full = check_toolpath(*g.checker, path_of(poses, tool.radius_mm), tool, o);
  EXPECT_EQ(proved.poses_checked, poses.size());
  EXPECT_EQ(full.poses_checked, poses.size());
  EXPECT_EQ(full.poses_by_symmetry, 0u);
  EXPECT_GT(proved.poses_by_symmetry, poses.size() / 2);
  EXPECT_EQ(proved.events.size(), full.events.size());
  ASSERT_EQ(proved.part_clearance.size(), full.part_clearance.size());
  for (std::size_t b = 0; b < full.part_clearance.size(); ++b) {
    EXPECT_NEAR(proved.part_clearance[b].min_clearance_mm, full.part_clearance[b].min_clearance_mm, 1e-9) << b;
  }
  // Speed is measured in bench/ (BM_CheckPoses), not here.
}

}  // namespace
}  // namespace helicam::collision

namespace helicam::collision {
namespace {

TEST(CheckToolpath, AStopRequestEndsTheCheckWithCancelledAndCountsItsWork) {
  const auto& g = d2_gear();
  const FlankSpot s = mid_working_flank();
  std::vector<toolpath::Pose> poses;
  for (int i = 0; i < 400; ++i) poses.push_back(pose_on(g.part, s.flank, s.r, s.phi + 1e-4 * i, kR, 0.0));
  const toolpath::Toolpath path = path_of(poses, kR);
  std::atomic<bool> stop{false};
  core::WorkCounter work;
  core::Execution execution;
  execution.threads = 2;
  execution.stop = &stop;
  execution.work = &work;
  const GougeReport clean = check_toolpath(*g.checker, path, ball_tool(), ball_only(), execution);
  EXPECT_EQ(clean.poses_checked, poses.size());
  EXPECT_EQ(work.done.load(), work.total.load());  // every pose and move counted
  stop = true;
  EXPECT_THROW((void)check_toolpath(*g.checker, path, ball_tool(), ball_only(), execution), core::Cancelled);
  EXPECT_THROW((void)respond(*g.checker, path, ball_tool(), ball_only(), {}, {}, execution), core::Cancelled);
}

}  // namespace
}  // namespace helicam::collision
