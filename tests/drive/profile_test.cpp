#include "helicam/drive/profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../support/designs.hpp"
#include "helicam/core/units.hpp"

namespace helicam::drive {
namespace {

void expect_contiguous(const AngularProfile& p) {
  for (std::size_t i = 1; i < p.segments.size(); ++i) {
    EXPECT_DOUBLE_EQ(p.segments[i].phi_begin_rad, p.segments[i - 1].phi_end_rad);
    EXPECT_NEAR(p.segments[i].z_begin_mm, p.segments[i - 1].z_end_mm(), 1e-12);
  }
  if (p.period_rad > 0) {
    EXPECT_NEAR(p.phi_end_rad() - p.phi_begin_rad(), p.period_rad, 1e-15);
    EXPECT_NEAR(p.segments.front().z_begin_mm, p.segments.back().z_end_mm(), 1e-12);
  }
}

TEST(Profile, CamIsASawtoothFromRootToCrest) {
  for (const DriveDesign& d : {test::d1(), test::d2()}) {
    const AngularProfile cam = cam_profile(d);
    expect_contiguous(cam);
    ASSERT_EQ(cam.segments.size(), 2u);
    EXPECT_EQ(cam.segments[0].kind, FlankKind::Working);
    EXPECT_GT(cam.segments[0].pitch_mm_per_rad, 0);
    EXPECT_NEAR(cam.z_at(d.lambda * wave_period_rad(d)), d.h_mm, 1e-12);
    // Periodic evaluation: any number of turns away.
    for (const double phi : {0.1, 1.3, 2.9}) {
      EXPECT_NEAR(cam.z_at(phi), cam.z_at(phi + 7 * wave_period_rad(d)), 1e-11);
      EXPECT_NEAR(cam.z_at(phi), cam.z_at(phi - 3 * core::two_pi), 1e-11);
    }
  }
}

TEST(Profile, GearHandsAreMirrorImages) {
  const DriveDesign d = test::d2();
  const AngularProfile standard = gear_profile(d, GearHand::Standard);
  const AngularProfile reversed = gear_profile(d, GearHand::Reversed);
  expect_contiguous(standard);
  expect_contiguous(reversed);
  for (double phi = -1.0; phi < 1.0; phi += 0.01) EXPECT_NEAR(standard.z_at(phi), reversed.z_at(-phi), 1e-12);
  const AngularProfile twice = mirrored(mirrored(standard));
  for (double phi = -1.0; phi < 1.0; phi += 0.01) EXPECT_NEAR(standard.z_at(phi), twice.z_at(phi), 1e-12);
}

TEST(Profile, ToothEndsCarryTheMatingPitches) {
  const DriveDesign d = test::d2();
  const Pitches p = pitches(d);
  const AngularProfile rear = tooth_rear_profile(d);
  const AngularProfile front = tooth_front_profile(d);
  expect_contiguous(rear);
  expect_contiguous(front);
  EXPECT_NEAR(rear.phi_begin_rad(), -0.5 * d.tooth_width_rad, 1e-15);
  EXPECT_NEAR(rear.phi_end_rad(), 0.5 * d.tooth_width_rad, 1e-15);
  // Rear: rests on the cam return flank (left) and working flank (right), vertex at z = 0, height hU/z_E.
  EXPECT_DOUBLE_EQ(rear.segments[0].pitch_mm_per_rad, -p.W2);
  EXPECT_DOUBLE_EQ(rear.segments[1].pitch_mm_per_rad, p.W1);
  EXPECT_NEAR(rear.segments[1].z_begin_mm, 0.0, 1e-15);
  EXPECT_NEAR(rear.segments[0].z_begin_mm, d.h_mm * d.U / d.z_E, 1e-12);
  // Mirrored front end (MATH.md): z = -p_E1 (phi_f - phi) left of the tip, -p_E2 (phi - phi_f) right; depth h.
  EXPECT_DOUBLE_EQ(front.segments[0].pitch_mm_per_rad, p.E1);
  EXPECT_DOUBLE_EQ(front.segments[1].pitch_mm_per_rad, -p.E2);
  EXPECT_NEAR(front.segments[0].z_begin_mm, -d.h_mm, 1e-12);
  EXPECT_NEAR(front.segments[1].phi_begin_rad - front.phi_begin_rad(), d.lambda * tooth_period_rad(d), 1e-15);
}

TEST(Profile, LiteralFrontEndIsTheMirrorOfTheConsistentOne) {
  DriveDesign d = test::d2();
  const AngularProfile consistent = tooth_front_profile(d);
  d.hand = FrontHand::Literal;
  const AngularProfile literal = tooth_front_profile(d);
  for (double phi = -0.07; phi < 0.07; phi += 0.001) EXPECT_NEAR(literal.z_at(phi), consistent.z_at(-phi), 1e-12);
  // At lambda = 0.5 they coincide.
  DriveDesign sym = test::d1();
  const AngularProfile a = tooth_front_profile(sym);
  sym.hand = FrontHand::Literal;
  const AngularProfile b = tooth_front_profile(sym);
  for (double phi = -0.07; phi < 0.07; phi += 0.001) EXPECT_NEAR(a.z_at(phi), b.z_at(phi), 1e-12);
}

TEST(Profile, NarrowToothClipsBothEnds) {
  DesignSpec s = test::spec(2, 40, 0.7);
  s.tooth_width_rad = core::deg_to_rad(6.0);
  const DriveDesign d = test::design(s);
  const AngularProfile rear = tooth_rear_profile(d);
  EXPECT_NEAR(rear.phi_end_rad() - rear.phi_begin_rad(), core::deg_to_rad(6.0), 1e-15);
  EXPECT_THROW((void)rear.z_at(core::deg_to_rad(3.5)), std::out_of_range);
}

TEST(Profile, BreakpointsCoverPeriodicCopies) {
  const DriveDesign d = test::d2();
  const AngularProfile cam = cam_profile(d);
  std::vector<double> b;
  cam.breakpoints_in(-0.1, core::two_pi + 0.1, b);
  // Roots at 0, pi, 2 pi and crests at 0.7 pi, 1.7 pi.
  EXPECT_EQ(b.size(), 5u);
}

}  // namespace
}  // namespace helicam::drive

namespace helicam::drive {
namespace {

TEST(Profile, TruncationMakesLandsAndKeepsTheRest) {
  const DriveDesign d = test::d2();
  const AngularProfile cam = cam_profile(d);
  const AngularProfile cut = truncated_above(cam, d.h_mm - 0.5);
  ASSERT_EQ(cut.segments.size(), 3u);
  EXPECT_EQ(cut.segments[1].kind, FlankKind::Land);
  EXPECT_DOUBLE_EQ(cut.segments[1].pitch_mm_per_rad, 0.0);
  EXPECT_NEAR(cut.period_rad, cam.period_rad, 0.0);
  for (double phi = 0.0; phi < core::two_pi; phi += 0.001) {
    EXPECT_NEAR(cut.z_at(phi), std::min(cam.z_at(phi), d.h_mm - 0.5), 1e-12);
  }
  // Land width: the crest loses 0.5 / p_W1 on the working side and 0.5 / p_W2 on the return side.
  const Pitches p = pitches(d);
  EXPECT_NEAR(cut.segments[1].phi_end_rad - cut.segments[1].phi_begin_rad, 0.5 / p.W1 + 0.5 / p.W2, 1e-12);
  const AngularProfile rear = tooth_rear_profile(d);
  const AngularProfile blunt = truncated_below(rear, 0.05);
  for (double phi = rear.phi_begin_rad(); phi <= rear.phi_end_rad(); phi += 0.0005) {
    EXPECT_NEAR(blunt.z_at(phi), std::max(rear.z_at(phi), 0.05), 1e-12);
  }
}

}  // namespace
}  // namespace helicam::drive
