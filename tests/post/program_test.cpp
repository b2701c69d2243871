#include "helicam/post/program.hpp"

#include <gtest/gtest.h>

#include "helicam/core/error.hpp"
#include "support.hpp"

namespace helicam::post {
namespace {

using test::kDeg;

std::vector<MotionBlock> motions(const MachineProgram& p) {
  std::vector<MotionBlock> out;
  for (const auto& item : p.items) {
    if (const auto* b = std::get_if<MotionBlock>(&item)) out.push_back(*b);
  }
  return out;
}

TEST(Program, ScrewIsOneExactBlockOnXyzc) {
  const Machine m = test::shipped("linuxcnc-xyzc");
  const MoveList moves = to_moves(test::sample_path());
  const MachineProgram p = make_program(moves, m);
  EXPECT_EQ(p.stats.screw_moves, 2);
  EXPECT_EQ(p.stats.screw_single_blocks, 2);
  EXPECT_EQ(p.stats.split_blocks, 0);
  // The -4 rad screw: C advances by +4 rad in one block (no unwinding, no split), X Y held.
  const auto b = motions(p);
  int found = 0;
  for (std::size_t i = 1; i < b.size(); ++i) {
    if (b[i].pose_index == 8) {  // the end of the second screw (after the pivot's four poses and the link)
      ++found;
      EXPECT_NEAR(b[i].joints.rotary_rad[0] - b[i - 1].joints.rotary_rad[0], 4.0, 1e-6);
      // X Y held up to the rounding of C to 1e-4 deg (X Y are solved for the rounded C).
      EXPECT_NEAR(b[i].joints.xyz_mm.x(), b[i - 1].joints.xyz_mm.x(), 1e-4);
      EXPECT_NEAR(b[i].joints.xyz_mm.y(), b[i - 1].joints.xyz_mm.y(), 1e-4);
      EXPECT_TRUE(b[i].inverse_time);
    }
  }
  EXPECT_EQ(found, 1);
  EXPECT_LT(p.stats.max_tip_deviation_mm, 1e-4);
}

TEST(Program, ARingOfCirclesIsPureRotationsOnXyzc) {
  // A roughing's ring: a flat end at r = 45 turned round the part axis in 37 circle pieces of odd angles (every end of
  // C rounded to 1e-4 deg, X Y solved for it). LinuxCNC runs a G93 block with a tiny linear part at the rotary's top
  // speed, so no block may move X, Y or Z: each is C alone, and the tip stays within the tolerance.
  using toolpath::FeedKind;
  toolpath::Toolpath tp;
  tp.ball_radius_mm = 2.0;
  tp.shape = toolpath::ToolShape::Flat;
  tp.poses.push_back(test::pose_at({45.0, 0.0, 20.0}, Eigen::Vector3d::UnitZ(), FeedKind::Rapid));
  tp.poses.push_back(test::pose_at({45.0, 0.0, 4.0}, Eigen::Vector3d::UnitZ(), FeedKind::Plunge));
  tp.moves.emplace_back(toolpath::LinearMove{});
  for (int k = 0; k < 37; ++k) {
    const toolpath::ScrewMove s{-(0.17 + 0.0123457 * k), 0.0};
    toolpath::Pose next = toolpath::screw_pose(tp.poses.back(), s, s.angle_rad);
    next.feed = FeedKind::Feed;
    tp.poses.push_back(next);
    tp.moves.emplace_back(s);
  }
  const Machine m = test::shipped("linuxcnc-xyzc");
  ProgramOptions o;
  o.tip_tolerance_mm = 0.005;
  const MachineProgram p = make_program(to_moves(tp), m, o);
  const auto b = motions(p);
  int rings = 0;
  for (std::size_t i = 1; i < b.size(); ++i) {
    if (b[i].rapid || b[i].joints.rotary_rad[0] == b[i - 1].joints.rotary_rad[0]) continue;
    ++rings;
    EXPECT_EQ(b[i].joints.xyz_mm, b[i - 1].joints.xyz_mm) << i;
    EXPECT_EQ(b[i].program.xyz_mm, b[i - 1].program.xyz_mm) << i;
  }
  EXPECT_GE(rings, 37);
  EXPECT_LE(p.stats.max_tip_deviation_mm, o.tip_tolerance_mm);
  // Without the tolerance to hold them in (0.4 of it is below the rounding noise), the words are X Y as solved.
  ProgramOptions tight = o;
  tight.tip_tolerance_mm = 1e-5;
  const auto t = motions(make_program(to_moves(tp), m, tight));
  int moved = 0;
  for (std::size_t i = 1; i < t.size(); ++i) moved += t[i].joints.xyz_mm != t[i - 1].joints.xyz_mm ? 1 : 0;
  EXPECT_GT(moved, 5);
}

TEST(Program, ScrewIsOneExactBlockOnTrtWithTiltedAxis) {
  const Machine m = test::shipped("linuxcnc-xyzac-trt");
  const MachineProgram p = make_program(to_moves(test::sample_path(20.0 * kDeg)), m);
  EXPECT_EQ(p.stats.screw_single_blocks, 2);
  EXPECT_GT(p.stats.split_blocks, 0);  // the link that changes the tilt is subdivided
  EXPECT_LE(p.stats.max_tip_deviation_mm, 0.001);
  EXPECT_LE(p.stats.max_axis_deviation_rad, 1e-4);
}

TEST(Program, TcpMachinesLinearizeScrewsWithinTolerance) {
  for (const char* name : {"fanuc-xyzac-tcp", "heidenhain-xyzac-tcpm", "sinumerik-xyzbc-traori"}) {
    const Machine m = test::shipped(name);
    for (const double tol : {0.01, 0.001}) {
      ProgramOptions o;
      o.tip_tolerance_mm = tol;
      const MachineProgram p = make_program(to_moves(test::sample_path(20.0 * kDeg)), m, o);
      EXPECT_EQ(p.stats.screw_single_blocks, 0) << name;
      EXPECT_LE(p.stats.max_tip_deviation_mm, tol) << name;
      // Chords of a helix of radius rho: about angle / sqrt(8 tol / rho) pieces, computed, not guessed.
      const double rho = 45.0 + 3.0 * std::sin(20.0 * kDeg);
      EXPECT_GE(p.stats.motion_blocks, static_cast<int>(4.0 / std::sqrt(8.0 * tol / rho))) << name;
      // Every feed block end is on the planned path.
      for (const MotionBlock& b : motions(p)) {
        if (b.move < 0 || b.rapid) continue;
        const ToolPose fk = forward(m, b.joints);
        EXPECT_LT((fk.tip_mm - b.planned.tip_mm).norm(), 1e-6) << name;
      }
    }
  }
}

TEST(Program, InverseTimeOnlyWithRotaryMotion) {
  const Machine m = test::shipped("linuxcnc-xyzc");
  const MachineProgram p = make_program(to_moves(test::sample_path()), m);
  for (const MotionBlock& b : motions(p)) {
    if (b.rapid || b.move < 0) continue;
    if (b.pose_index == 2 || b.pose_index == 8) {  // the two screws
      EXPECT_TRUE(b.inverse_time);
      EXPECT_GT(b.feed, 0.0);
    } else {
      EXPECT_FALSE(b.inverse_time);
    }
  }
}

TEST(Program, PoseOutOfLimitsFailsNamingThePose) {
  const Machine m = test::shipped("linuxcnc-xyzc");
  toolpath::Toolpath tp = test::sample_path();
  tp.poses[3].center_mm.x() = 500.0;  // beyond X travel whatever C
  tp.poses[3].center_mm.y() = 500.0;
  try {
    make_program(to_moves(tp), m);
    FAIL();
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("pose 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace helicam::post
