// LinuxCNC's standalone interpreter as an outside check of every LinuxCNC program emitted here.

#include <gtest/gtest.h>

#include "support.hpp"

namespace helicam::post {
namespace {

using test::kDeg;

/// Dense samples of the planned tool tip and axis of every motion move (index into MoveList::moves).
std::map<int, std::vector<ToolPose>> planned_paths(const MoveList& moves) {
  std::map<int, std::vector<ToolPose>> out;
  ToolPose at;
  bool have = false;
  const int n = 4000;
  for (std::size_t i = 0; i < moves.moves.size(); ++i) {
    const CanonMove& mv = moves.moves[i];
    if (const auto* r = std::get_if<Rapid>(&mv)) {
      at = r->to;
      have = true;
    } else if (const auto* f = std::get_if<LinearFeed>(&mv)) {
      auto& v = out[static_cast<int>(i)];
      for (int k = 0; k <= n; ++k) v.push_back(linear_at(at, f->to, moves.cl_height_mm, static_cast<double>(k) / n));
      at = f->to;
    } else if (const auto* s = std::get_if<ScrewFeed>(&mv)) {
      auto& v = out[static_cast<int>(i)];
      for (int k = 0; k <= n; ++k) v.push_back(screw_at(at, s->pitch_mm_per_rad, s->angle_rad * k / n));
      at = s->to;
    } else if (const auto* a = std::get_if<ArcFeed>(&mv)) {
      auto& v = out[static_cast<int>(i)];
      for (int k = 0; k <= n; ++k) v.push_back(arc_at(at, a->centre_mm, a->normal, a->angle_rad * k / n));
      at = a->to;
    }
  }
  (void)have;
  return out;
}

/// Distance of (tip, axis) to a sampled path: tip to the polyline, axis to the axis at the foot point.
std::pair<double, double> distance_to(const std::vector<ToolPose>& path, const ToolPose& q) {
  double best = 1e300;
  double best_axis = 0.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector3d a = path[k].tip_mm;
    const Eigen::Vector3d d = path[k + 1].tip_mm - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((q.tip_mm - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (a + t * d - q.tip_mm).norm();
    if (dist < best) {
      best = dist;
      const Eigen::Vector3d axis = ((1.0 - t) * path[k].axis + t * path[k + 1].axis).normalized();
      best_axis = core::angle_between(axis, q.axis);
    }
  }
  return {best, best_axis};
}

struct Case {
  std::string machine;
  toolpath::Toolpath path;
  std::string tag;
};

/// A second, longer path: helix passes at r = 30 .. 45 step 5 alternating direction, radial links between.
toolpath::Toolpath helix_passes(double tilt) {
  using toolpath::FeedKind;
  toolpath::Toolpath tp;
  tp.ball_radius_mm = 3.0;
  double phi = 0.2;
  tp.poses.push_back(test::pose_at({30.0 * std::cos(phi), 30.0 * std::sin(phi), 20.0}, test::tilted(phi, tilt), FeedKind::Rapid));
  double z = 4.0;
  tp.poses.push_back(test::pose_at({30.0 * std::cos(phi), 30.0 * std::sin(phi), z}, test::tilted(phi, tilt), FeedKind::Plunge));
  tp.moves.emplace_back(toolpath::LinearMove{});
  double dir = 1.0;
  for (double r = 30.0; r <= 45.0 + 1e-9; r += 5.0) {
    const toolpath::ScrewMove s{dir * 2.6, -0.35};
    toolpath::Pose p = toolpath::screw_pose(tp.poses.back(), s, s.angle_rad);
    p.feed = FeedKind::Feed;
    tp.poses.push_back(p);
    tp.moves.emplace_back(s);
    phi += s.angle_rad;
    z = p.center_mm.z();
    if (r + 5.0 <= 45.0 + 1e-9) {
      const double t2 = tilt > 0.0 ? tilt + 2.0 * kDeg * (r - 30.0) / 5.0 : 0.0;
      tp.poses.push_back(test::pose_at({(r + 5.0) * std::cos(phi), (r + 5.0) * std::sin(phi), z + 0.9},
                                       test::tilted(phi, t2), FeedKind::Link));
      tp.moves.emplace_back(toolpath::LinearMove{});
    }
    dir = -dir;
  }
  tp.poses.push_back(test::pose_at(tp.poses.back().center_mm + Eigen::Vector3d(0, 0, 20.0), tp.poses.back().axis, FeedKind::Retract));
  tp.moves.emplace_back(toolpath::LinearMove{});
  return tp;
}

TEST(Rs274, EveryLinuxCncProgramRunsAndReproducesThePlan) {
  const std::vector<Case> cases = {
      {"linuxcnc-xyzc", test::sample_path(), "xyzc-sample"},
      {"linuxcnc-xyzc", helix_passes(0.0), "xyzc-passes"},
      {"linuxcnc-xyzac-trt", test::sample_path(20.0 * kDeg), "trt-sample"},
      {"linuxcnc-xyzac-trt", helix_passes(25.0 * kDeg), "trt-passes"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.tag);
    const Machine m = test::shipped(c.machine);
    ProgramOptions o;
    o.tip_tolerance_mm = 0.005;
    o.axis_tolerance_rad = 1e-4;
    const MoveList moves = to_moves(c.path);
    const MachineProgram program = make_program(moves, m, o);
    const Gcode g = emit_gcode(program, m, {});
    const test::Rs274Result r = test::run_rs274(g.text, c.tag);
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text << "\n" << g.text;
    EXPECT_EQ(r.stderr_text, "");
    ASSERT_EQ(r.motions.size(), g.motion_items.size()) << g.text;
    const auto paths = planned_paths(moves);
    int checked_ends = 0;
    int checked_samples = 0;
    double worst_tip = 0.0, worst_axis = 0.0, worst_interp = 0.0;
    for (std::size_t i = 0; i < r.motions.size(); ++i) {
      const MotionBlock& b = std::get<MotionBlock>(program.items[g.motion_items[i]]);
      EXPECT_EQ(r.motions[i].feed, !b.rapid) << i;
      const Joints j = test::joints_of(m, r.motions[i]);
      if (b.move >= 0) {
        const ToolPose fk = forward(m, j);
        worst_tip = std::max(worst_tip, (fk.tip_mm - b.planned.tip_mm).norm());
        worst_axis = std::max(worst_axis, core::angle_between(fk.axis, b.planned.axis));
        EXPECT_LT((fk.tip_mm - b.planned.tip_mm).norm(), 1e-4) << "block " << i;
        EXPECT_LT(core::angle_between(fk.axis, b.planned.axis), 1e-6) << "block " << i;
        ++checked_ends;
      }
      const auto path = paths.find(b.move);
      if (i == 0 || b.rapid || path == paths.end()) continue;
      const Joints j0 = test::joints_of(m, r.motions[i - 1]);
      for (int k = 1; k < 24; ++k) {
        const double t = k / 24.0;
        Joints jt = test::interpolate_canon(j0, j, r.motions[i], t);
        const auto [dt, da] = distance_to(path->second, forward(m, jt));
        worst_interp = std::max(worst_interp, dt);
        // The tolerance plus the interpreter's printed resolution (1e-4 mm, 1e-4 deg).
        EXPECT_LE(dt, o.tip_tolerance_mm + 2e-4) << "block " << i << " t " << t;
        EXPECT_LE(da, o.axis_tolerance_rad + 4e-6) << "block " << i << " t " << t;
        ++checked_samples;
      }
    }
    EXPECT_GT(checked_ends, 4);
    int arcs = 0;
    for (const auto& c2 : r.motions) arcs += c2.arc ? 1 : 0;
    EXPECT_EQ(arcs, program.stats.arc_blocks);
    if (c.tag.find("sample") != std::string::npos) {
      EXPECT_EQ(program.stats.arc_blocks, 1) << "the pivot is one arc block";
    }
    EXPECT_GT(checked_samples, 20);
    RecordProperty(c.tag + "_blocks", static_cast<int>(r.motions.size()));
    RecordProperty(c.tag + "_bytes", static_cast<int>(g.text.size()));
    RecordProperty(c.tag + "_worst_end_tip_nm", static_cast<int>(worst_tip * 1e6));
    RecordProperty(c.tag + "_worst_end_axis_nrad", static_cast<int>(worst_axis * 1e9));
    RecordProperty(c.tag + "_worst_interp_nm", static_cast<int>(worst_interp * 1e6));
  }
}

TEST(Rs274, ScrewIsOneStraightFeedOnXyzc) {
  const Machine m = test::shipped("linuxcnc-xyzc");
  toolpath::Toolpath tp;
  tp.ball_radius_mm = 3.0;
  tp.poses.push_back(test::pose_at({40.0, 0.0, 10.0}, Eigen::Vector3d::UnitZ(), toolpath::FeedKind::Rapid));
  const toolpath::ScrewMove s{6.0 * std::numbers::pi, 0.5};  // three turns
  toolpath::Pose end = toolpath::screw_pose(tp.poses[0], s, s.angle_rad);
  end.feed = toolpath::FeedKind::Feed;
  tp.poses.push_back(end);
  tp.moves.emplace_back(s);
  const MachineProgram program = make_program(to_moves(tp), m);
  const Gcode g = emit_gcode(program, m, {});
  const test::Rs274Result r = test::run_rs274(g.text, "xyzc-screw");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  int feeds = 0;
  for (const auto& c : r.motions) feeds += c.feed ? 1 : 0;
  EXPECT_EQ(feeds, 1) << g.text;
  EXPECT_EQ(program.stats.screw_single_blocks, 1);
  // C turned by -1080 deg and Z rose by 0.5 * 6 pi in that one block.
  const auto& first = r.motions[r.motions.size() - 3];  // the block before the feed
  const auto& feed = r.motions[r.motions.size() - 2];
  EXPECT_NEAR(feed.v[5] - first.v[5], -1080.0, 1e-4);
  EXPECT_NEAR(feed.v[2] - first.v[2], 3.0 * std::numbers::pi, 1e-4);
}

}  // namespace
}  // namespace helicam::post
