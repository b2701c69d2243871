#include "helicam/drive/drive_design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../support/designs.hpp"
#include "helicam/core/units.hpp"

namespace helicam::drive {
namespace {

using core::deg_to_rad;
using core::rad_to_deg;
using test::spec;

/// |a - b| within 4 significant digits of the golden value.
void expect_4sig(double value, double golden) { EXPECT_NEAR(value, golden, 0.5e-3 * std::abs(golden)) << golden; }

TEST(DriveDesignIdentities, HoldForASweepOfLambdaAndSizes) {
  const std::pair<int, int> sizes[] = {{1, 20}, {2, 40}, {3, 50}, {2, 101}, {4, 27}};
  for (const auto& [U, z_E] : sizes) {
    for (double lambda = 0.05; lambda < 0.951; lambda += 0.05) {
      const DriveDesign d = test::design(test::frictionless(spec(U, z_E, lambda, 6.0, 30.0, 45.0)));
      const Pitches p = pitches(d);
      const double target = static_cast<double>(U) / z_E;
      // Every flank rises exactly h over its angular extent.
      EXPECT_NEAR(p.W1 * lambda * wave_period_rad(d), d.h_mm, 1e-12);
      EXPECT_NEAR(p.W2 * (1 - lambda) * wave_period_rad(d), d.h_mm, 1e-12);
      EXPECT_NEAR(p.E1 * lambda * tooth_period_rad(d), d.h_mm, 1e-12);
      EXPECT_NEAR(p.E2 * (1 - lambda) * tooth_period_rad(d), d.h_mm, 1e-12);
      for (const double r : {30.0, 33.3, 37.5, 41.0, 45.0}) {
        const FlankAngles a = flank_angles(d, r);
        EXPECT_NEAR(std::tan(a.theta1) * std::tan(a.alpha1), target, 1e-14);
        EXPECT_NEAR(std::tan(a.theta2) * std::tan(a.alpha2), target, 1e-14);
        EXPECT_NEAR(std::tan(a.theta1) / std::tan(a.theta2), (1 - lambda) / lambda, 1e-12);
        EXPECT_NEAR(std::tan(a.alpha2) / std::tan(a.alpha1), (1 - lambda) / lambda, 1e-12);
      }
    }
  }
}

TEST(DriveDesignIdentities, AnglesMoveWithLambdaAsTheFormulasSay) {
  // MATH.md: with lambda growing, theta1 decreases, theta2 increases, alpha1 increases, alpha2 decreases.
  FlankAngles previous = flank_angles(test::design(spec(2, 40, 0.05)), 37.5);
  for (double lambda = 0.1; lambda < 0.951; lambda += 0.05) {
    const FlankAngles a = flank_angles(test::design(test::frictionless(spec(2, 40, lambda))), 37.5);
    EXPECT_LT(a.theta1, previous.theta1);
    EXPECT_GT(a.theta2, previous.theta2);
    EXPECT_GT(a.alpha1, previous.alpha1);
    EXPECT_LT(a.alpha2, previous.alpha2);
    previous = a;
  }
}

TEST(DriveDesignGolden, D1) {
  const DriveDesign d = test::d1();
  EXPECT_EQ(d.z_O, 38);
  EXPECT_EQ(d.sigma, +1);
  const Pitches p = pitches(d);
  expect_4sig(p.W1, 3.8197);
  expect_4sig(p.W2, 3.8197);
  expect_4sig(p.E1, 76.3944);
  expect_4sig(p.E2, 76.3944);
  const double theta[] = {7.26, 5.82, 4.85};
  const double alpha[] = {21.44, 26.15, 30.50};
  const double radii[] = {30.0, 37.5, 45.0};
  for (int i = 0; i < 3; ++i) {
    const FlankAngles a = flank_angles(d, radii[i]);
    EXPECT_NEAR(rad_to_deg(a.theta1), theta[i], 0.005);
    EXPECT_NEAR(rad_to_deg(a.theta2), theta[i], 0.005);
    EXPECT_NEAR(rad_to_deg(a.alpha1), alpha[i], 0.005);
    EXPECT_NEAR(rad_to_deg(a.alpha2), alpha[i], 0.005);
  }
  const Ratios r = ratios(d);
  EXPECT_DOUBLE_EQ(r.carrier_fixed, 20.0);
  EXPECT_DOUBLE_EQ(r.gear_fixed, -19.0);
  expect_4sig(r.cam_fixed, 1.05263);
  // Slot wall 2 pi U / (z_E (z_E - U)) rad: only 0.25 mm at r = 30 in D1.
  EXPECT_NEAR(slot_wall_mm(d, 30.0), 30.0 * core::two_pi * 2 / (40.0 * 38.0), 1e-12);
  EXPECT_NEAR(slot_wall_mm(d, 30.0), 0.248, 0.0005);
}

TEST(DriveDesignGolden, D2) {
  const DriveDesign d = test::d2();
  const Pitches p = pitches(d);
  expect_4sig(p.W1, 2.7284);
  expect_4sig(p.W2, 6.3662);
  expect_4sig(p.E1, 54.5674);
  expect_4sig(p.E2, 127.3240);
  const double theta1[] = {5.20, 4.16, 3.47};
  const double theta2[] = {11.98, 9.63, 8.05};
  const double alpha1[] = {28.80, 34.50, 39.51};
  const double alpha2[] = {13.26, 16.41, 19.46};
  const double radii[] = {30.0, 37.5, 45.0};
  for (int i = 0; i < 3; ++i) {
    const FlankAngles a = flank_angles(d, radii[i]);
    EXPECT_NEAR(rad_to_deg(a.theta1), theta1[i], 0.005);
    EXPECT_NEAR(rad_to_deg(a.theta2), theta2[i], 0.006);
    EXPECT_NEAR(rad_to_deg(a.alpha1), alpha1[i], 0.005);
    EXPECT_NEAR(rad_to_deg(a.alpha2), alpha2[i], 0.005);
  }
  // The groove bisector leans (alpha1 - alpha2)/2 = 7.8 deg at R_f.
  const FlankAngles at_rf = flank_angles(d, 30.0);
  EXPECT_NEAR(rad_to_deg(0.5 * (at_rf.alpha1 - at_rf.alpha2)), 7.8, 0.05);
  expect_4sig(velocity_jump_mm_per_rad(d), 2.7284 + 6.3662);
  EXPECT_NEAR(rad_to_deg(jam_margin_rad(d)), 13.258 - rad_to_deg(std::atan(0.1)), 0.005);
}

TEST(DriveDesignSymmetric, LambdaHalfReducesEveryPair) {
  for (const auto& [U, z_E] : {std::pair{2, 40}, std::pair{3, 31}, std::pair{1, 12}}) {
    const DriveDesign d = test::design(spec(U, z_E, 0.5));
    const Pitches p = pitches(d);
    EXPECT_DOUBLE_EQ(p.W1, p.W2);
    EXPECT_DOUBLE_EQ(p.E1, p.E2);
    EXPECT_NEAR(p.W1, d.h_mm * U / core::pi, 1e-12);  // hU / pi
    EXPECT_NEAR(p.E1, d.h_mm * z_E / core::pi, 1e-12);
    const FlankAngles a = flank_angles(d, 40.0);
    EXPECT_DOUBLE_EQ(a.theta1, a.theta2);
    EXPECT_DOUBLE_EQ(a.alpha1, a.alpha2);
  }
}

TEST(DriveDesignDefaults, ToothCountAndWidthFollowTheHand) {
  const DriveDesign mirrored = test::d2();
  EXPECT_EQ(mirrored.z_O, 38);
  EXPECT_DOUBLE_EQ(mirrored.tooth_width_rad, core::two_pi / 40);
  DesignSpec s = spec(2, 40, 0.7);
  s.hand = FrontHand::Literal;
  s.tooth_width_rad = deg_to_rad(8.0);
  const DriveDesign literal = test::design(s);
  EXPECT_EQ(literal.z_O, 42);
  EXPECT_EQ(literal.sigma, -1);
  EXPECT_DOUBLE_EQ(ratios(literal).carrier_fixed, -20.0);
  EXPECT_DOUBLE_EQ(ratios(literal).gear_fixed, 21.0);
  EXPECT_NEAR(ratios(literal).cam_fixed, 40.0 / 42.0, 1e-15);
}

TEST(DriveDesignDefaults, LambdaHalfAcceptsEitherCountWhateverTheHand) {
  DesignSpec s = spec(2, 40, 0.5);
  s.z_O = 42;
  s.tooth_width_rad = deg_to_rad(8.0);
  const DriveDesign d = test::design(s);
  EXPECT_EQ(d.sigma, -1);
  s.hand = FrontHand::Literal;
  s.z_O = 38;
  s.tooth_width_rad.reset();
  EXPECT_EQ(test::design(s).sigma, +1);
}

TEST(DriveDesignDefaults, DivisorToothCountIsConsistent) {
  DesignSpec s = spec(2, 40, 0.7);
  s.z_O = 19;  // every other slot of 38
  const DriveDesign d = test::design(s);
  EXPECT_EQ(d.sigma, +1);
}

/// The problems of a spec, which must have some.
std::vector<core::Diagnostic> problems(const DesignSpec& s) {
  DesignResult r = make_design(s);
  EXPECT_FALSE(r.design.has_value());
  return r.problems;
}

const core::Diagnostic* find(const std::vector<core::Diagnostic>& ps, const std::string& key) {
  for (const auto& p : ps) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

TEST(DriveDesignValidation, LambdaOutsideTheOpenInterval) {
  for (const double lambda : {0.0, 1.0, -0.2, 1.2, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const auto ps = problems(spec(2, 40, lambda));
    ASSERT_EQ(ps.size(), 1u) << lambda;
    EXPECT_EQ(ps[0].key, "lambda");
    EXPECT_NE(ps[0].message.find("(0, 1)"), std::string::npos);
  }
}

TEST(DriveDesignValidation, RadiiHeightAndCounts) {
  EXPECT_TRUE(find(problems(spec(2, 40, 0.7, 6.0, 45.0, 45.0)), "R_f_mm"));
  EXPECT_TRUE(find(problems(spec(2, 40, 0.7, 6.0, 50.0, 45.0)), "R_f_mm"));
  EXPECT_TRUE(find(problems(spec(2, 40, 0.7, 6.0, -1.0, 45.0)), "R_f_mm"));
  EXPECT_TRUE(find(problems(spec(2, 40, 0.7, 0.0)), "h_mm"));
  EXPECT_TRUE(find(problems(spec(2, 40, 0.7, -6.0)), "h_mm"));
  EXPECT_TRUE(find(problems(spec(0, 40, 0.7)), "U"));
  EXPECT_TRUE(find(problems(spec(2, 2, 0.7)), "z_E"));
  EXPECT_TRUE(find(problems(spec(2, 1, 0.7)), "z_E"));
}

TEST(DriveDesignValidation, ToothCountEqualToGearTeethIsImpossible) {
  DesignSpec s = spec(2, 40, 0.7);
  s.z_O = 40;
  const auto ps = problems(s);
  const core::Diagnostic* p = find(ps, "z_O");
  ASSERT_TRUE(p);
  EXPECT_NE(p->message.find("impossible"), std::string::npos);
  EXPECT_NE(p->message.find("38"), std::string::npos);
}

TEST(DriveDesignValidation, HandAndToothCountThatJam) {
  DesignSpec literal = spec(2, 40, 0.7);
  literal.hand = FrontHand::Literal;
  literal.z_O = 38;
  const auto literal_problems = problems(literal);
  const core::Diagnostic* p = find(literal_problems, "z_O");
  ASSERT_TRUE(p);
  EXPECT_NE(p->message.find("jams"), std::string::npos);
  EXPECT_NE(p->message.find("simulation"), std::string::npos);
  EXPECT_NE(p->message.find("42"), std::string::npos);

  DesignSpec mirrored = spec(2, 40, 0.7);
  mirrored.z_O = 42;
  mirrored.tooth_width_rad = deg_to_rad(8.0);
  const auto ps = problems(mirrored);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].key, "z_O");
}

TEST(DriveDesignValidation, ToothWidth) {
  DesignSpec s = spec(2, 40, 0.7);
  s.tooth_width_rad = deg_to_rad(9.6);  // wider than 360/z_E
  EXPECT_TRUE(find(problems(s), "tooth_width_deg"));
  s.tooth_width_rad = deg_to_rad(3.0);  // vertices 1.8 deg off centre: needs > 3.6 deg
  EXPECT_TRUE(find(problems(s), "tooth_width_deg"));
  s.tooth_width_rad = deg_to_rad(-1.0);
  EXPECT_TRUE(find(problems(s), "tooth_width_deg"));
  // Literal hand: 42 slots of 8.571 deg; the full 9 deg does not fit, neither does 8.6.
  DesignSpec literal = spec(2, 40, 0.7);
  literal.hand = FrontHand::Literal;
  const auto missing_problems = problems(literal);
  const core::Diagnostic* missing = find(missing_problems, "tooth_width_deg");
  ASSERT_TRUE(missing);
  EXPECT_NE(missing->message.find("not set"), std::string::npos);
  literal.tooth_width_rad = deg_to_rad(8.6);
  const auto wide_problems = problems(literal);
  const core::Diagnostic* too_wide = find(wide_problems, "tooth_width_deg");
  ASSERT_TRUE(too_wide);
  EXPECT_NE(too_wide->message.find("slot pitch"), std::string::npos);
}

TEST(DriveDesignValidation, ReturnStrokeJam) {
  DesignSpec s = spec(2, 40, 0.7);
  s.friction_coefficient = 0.3;  // friction angle 16.7 deg > alpha2(R_f) = 13.26 deg
  const auto ps = problems(s);
  const core::Diagnostic* p = find(ps, "friction_coefficient");
  ASSERT_TRUE(p);
  EXPECT_NE(p->message.find("jams"), std::string::npos);
  s.friction_coefficient = -0.1;
  EXPECT_TRUE(find(problems(s), "friction_coefficient"));
}

TEST(DriveDesignValidation, MissingRequiredFields) {
  const auto ps = problems(DesignSpec{});
  for (const char* key : {"U", "z_E", "lambda", "h_mm", "R_f_mm", "R_a_mm"}) {
    const core::Diagnostic* p = find(ps, key);
    ASSERT_TRUE(p) << key;
    EXPECT_EQ(p->message.rfind("missing", 0), 0u);
  }
}

TEST(DriveDesignValidation, ReportsAllProblemsTogether) {
  DesignSpec s = spec(2, 40, 1.5, -6.0, 50.0, 45.0);
  s.friction_coefficient = -1.0;
  const auto ps = problems(s);
  EXPECT_TRUE(find(ps, "lambda"));
  EXPECT_TRUE(find(ps, "h_mm"));
  EXPECT_TRUE(find(ps, "R_f_mm"));
  EXPECT_TRUE(find(ps, "friction_coefficient"));
}

}  // namespace
}  // namespace helicam::drive
