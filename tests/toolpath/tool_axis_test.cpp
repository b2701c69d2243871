#include "helicam/toolpath/tool_axis.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "helicam/core/units.hpp"
#include "helicam/toolpath/plan.hpp"
#include "support.hpp"

namespace helicam::toolpath {
namespace {

TEST(ToolAxis, GearGrooveBisectorLeansHalfTheFlankAngleDifference) {
  const auto d = helicam::test::d2();
  const surface::PartFaces gear = test::gear(d);
  const drive::FlankAngles a = drive::flank_angles(d, d.R_f_mm);
  const double expected = 0.5 * (a.alpha1 - a.alpha2);  // 7.77 deg at R_f in D2
  EXPECT_NEAR(core::rad_to_deg(expected), 7.77, 0.01);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(std::abs(groove_lean_rad(gear, static_cast<int>(k), d.R_f_mm)), expected, 1e-9) << k;
  }
  // At lambda = 0.5 the groove is symmetric: no lean.
  EXPECT_NEAR(groove_lean_rad(test::gear(helicam::test::d1()), 0, 30.0), 0.0, 1e-12);
}

TEST(ToolAxis, FixedAxisIsThePartAxisAndBisectorPlansBoundTheAxisStep) {
  const auto d = helicam::test::d2();
  const surface::PartFaces gear = test::gear(d);
  PlanOptions fixed;
  fixed.r_max_mm = 30.5;
  const PlanResult f = plan_finishing(gear, test::ball(0.5, 1.5), fixed);
  ASSERT_TRUE(f.ok);
  for (const Pose& p : f.path.poses) ASSERT_LT((p.axis - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  PlanOptions bisector = fixed;
  bisector.axis = GrooveBisector{};
  bisector.smoothing.max_step_rad = 0.03;
  const PlanResult b = plan_finishing(gear, test::ball(0.5, 1.5), bisector);
  ASSERT_TRUE(b.ok);
  EXPECT_LE(b.stats.max_axis_step_rad, 0.03 + 1e-12);
  EXPECT_LE(max_axis_step_rad(b.path.poses, b.path.moves), 0.03 + 1e-12);
  // The axes lean: the largest tilt from the part axis is the bisector lean at the inner radius, or more.
  double largest = 0.0;
  for (const Pose& p : b.path.poses) largest = std::max(largest, std::acos(std::clamp(p.axis.z(), -1.0, 1.0)));
  const drive::FlankAngles a = drive::flank_angles(d, d.R_f_mm);
  EXPECT_GE(largest, 0.5 * (a.alpha1 - a.alpha2) - 1e-3);
  for (const Pose& p : b.path.poses) EXPECT_NEAR(p.axis.norm(), 1.0, 1e-12);
}

TEST(ToolAxis, ClearanceSearchTiltsUntilTheCallbackIsSatisfied) {
  const auto d = helicam::test::d2();
  const surface::PartFaces gear = test::gear(d);
  // A stand-in clearance that wants the axis at least 0.2 rad from the part axis.
  ClearanceSearch search;
  search.base = FixedAxis{};
  search.clearance = [](const Pose& p) { return std::acos(std::clamp(p.axis.z(), -1.0, 1.0)) - 0.2; };
  search.required_clearance_mm = 0.0;
  Pose pose = contact_pose(gear, 0, 35.0, gear.flanks[0].surface.domain.phi_min_rad + 0.01, 0.5);
  const AxisChoice c = choose_axis(gear, pose, Eigen::Vector3d::UnitX(), search);
  EXPECT_TRUE(c.met);
  EXPECT_GE(std::acos(c.axis.z()), 0.2 - 1e-12);
  EXPECT_LE(std::acos(c.axis.z()), search.max_tilt_rad + 1e-12);
}

}  // namespace
}  // namespace helicam::toolpath
