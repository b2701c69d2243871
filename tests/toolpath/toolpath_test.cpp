#include "helicam/toolpath/toolpath.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "helicam/toolpath/strategy.hpp"
#include "support.hpp"

namespace helicam::toolpath {
namespace {

TEST(Screw, ReproducesTheSampledClPath) {
  for (const auto& d : {helicam::test::d1(), helicam::test::d2()}) {
    for (const auto& part : {test::cam(d), test::gear(d)}) {
      for (int k = 0; k < 2; ++k) {
        const double R = 0.5;
        const PassChain c = helix_pass_on_flank(part, k, 37.3, R);
        ASSERT_EQ(c.poses.size(), 2u);
        const auto& s = std::get<ScrewMove>(c.moves[0]);
        // Every sample of the screw is the exact CL of the contact at the same (r, phi).
        for (const Pose& p : sample_screw(c.poses[0], s, 50)) {
          const Pose exact = contact_pose(part, k, 37.3, p.phi_rad, R);
          EXPECT_LT((p.center_mm - exact.center_mm).norm(), 1e-9);
          EXPECT_LT((p.contact_mm - exact.contact_mm).norm(), 1e-9);
        }
        EXPECT_LT((screw_pose(c.poses[0], s, s.angle_rad).center_mm - c.poses[1].center_mm).norm(), 1e-9);
        ScrewMove found;
        EXPECT_TRUE(screw_between(c.poses[0], c.poses[1], s.pitch_mm_per_rad, 1e-9, found));
        EXPECT_NEAR(found.angle_rad, s.angle_rad, 1e-15);
      }
    }
  }
}

TEST(Screw, SamplingMeetsTheChordToleranceAndReverses) {
  const auto part = test::cam(helicam::test::d2());
  PassChain c = helix_pass_on_flank(part, 0, 40.0, 1.0);
  Toolpath t;
  t.ball_radius_mm = 1.0;
  t.poses = c.poses;
  t.moves = c.moves;
  const Toolpath s = sampled(t, 0.001);
  ASSERT_GT(s.poses.size(), 10u);
  for (std::size_t i = 0; i + 1 < s.poses.size(); ++i) {
    // Chord midpoint against the exact screw position halfway.
    const Pose mid = contact_pose(part, 0, 40.0, 0.5 * (s.poses[i].phi_rad + s.poses[i + 1].phi_rad), 1.0);
    EXPECT_LT((0.5 * (s.poses[i].center_mm + s.poses[i + 1].center_mm) - mid.center_mm).norm(), 0.001);
  }
  EXPECT_NEAR(path_length_mm(s), path_length_mm(t), 1e-3);
  reverse_chain(c.poses, c.moves);
  const auto& r = std::get<ScrewMove>(c.moves[0]);
  EXPECT_LT((screw_pose(c.poses[0], r, r.angle_rad).center_mm - c.poses[1].center_mm).norm(), 1e-9);
}

}  // namespace
}  // namespace helicam::toolpath
