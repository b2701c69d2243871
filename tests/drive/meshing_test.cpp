#include "helicam/drive/meshing.hpp"

#include <gtest/gtest.h>

#include "../support/designs.hpp"
#include "helicam/core/units.hpp"

namespace helicam::drive {
namespace {

using test::spec;

constexpr double kConstant_mm = 1e-9;

TEST(Meshing, ConsistentHandGivesConstantToothLength) {
  const std::pair<int, int> sizes[] = {{1, 20}, {2, 40}, {3, 50}, {2, 31}};
  for (const auto& [U, z_E] : sizes) {
    for (double lambda = 0.05; lambda < 0.951; lambda += 0.15) {
      const DriveDesign d = test::design(test::frictionless(spec(U, z_E, lambda)));
      const MeshingResult m = simulate_meshing(d, {1000, std::nullopt});
      EXPECT_LT(m.max_tooth_length_variation_mm, kConstant_mm) << U << " " << z_E << " " << lambda;
    }
  }
}

TEST(Meshing, LiteralHandWithReversedGearAndMoreTeethIsConsistentToo) {
  DesignSpec s = spec(2, 40, 0.7);
  s.hand = FrontHand::Literal;
  s.tooth_width_rad = core::deg_to_rad(8.0);
  const DriveDesign d = test::design(s);
  EXPECT_EQ(d.z_O, 42);
  EXPECT_LT(simulate_meshing(d).max_tooth_length_variation_mm, kConstant_mm);
}

TEST(Meshing, LiteralFrontEndJamsAtLambdaPointSeven) {
  // The source read literally: its front end, its gear, z_O = z_E - U. MATH.md: 3.4 mm in D2.
  DriveDesign d = test::d2();
  d.hand = FrontHand::Literal;
  const MeshingResult m = simulate_meshing(d, {3600, GearHand::Standard});
  EXPECT_NEAR(m.max_tooth_length_variation_mm, 3.42, 0.01);
}

TEST(Meshing, WrongToothCountForTheHandJams) {
  // z_O = z_E + U with the mirrored hand, z_O = z_E - U with the literal hand.
  DriveDesign mirrored = test::d2();
  mirrored.z_O = 42;
  mirrored.tooth_width_rad = core::deg_to_rad(8.0);
  EXPECT_GT(simulate_meshing(mirrored).max_tooth_length_variation_mm, 1.0);
  DriveDesign literal = test::d2();
  literal.hand = FrontHand::Literal;
  literal.sigma = -1;
  EXPECT_GT(simulate_meshing(literal).max_tooth_length_variation_mm, 1.0);
}

TEST(Meshing, LambdaHalfHidesTheHand) {
  DriveDesign d = test::d1();
  d.hand = FrontHand::Literal;
  EXPECT_LT(simulate_meshing(d, {3600, GearHand::Standard}).max_tooth_length_variation_mm, kConstant_mm);
  d.z_O = 42;
  d.tooth_width_rad = core::deg_to_rad(8.0);
  EXPECT_LT(simulate_meshing(d, {3600, GearHand::Reversed}).max_tooth_length_variation_mm, kConstant_mm);
  d.hand = FrontHand::Mirrored;
  EXPECT_LT(simulate_meshing(d, {3600, GearHand::Reversed}).max_tooth_length_variation_mm, kConstant_mm);
}

TEST(Meshing, TeethOnTheWorkingFlankScaleWithLambda) {
  // On average lambda z_O teeth are on a working flank: 26.6 of 38 at lambda 0.7 against 19 at 0.5.
  EXPECT_NEAR(simulate_meshing(test::d2()).mean_teeth_on_working_flank, 26.6, 0.02);
  EXPECT_NEAR(simulate_meshing(test::d1()).mean_teeth_on_working_flank, 19.0, 0.02);
}

TEST(Meshing, DivisorToothCountMeshes) {
  DesignSpec s = spec(2, 40, 0.7);
  s.z_O = 19;
  EXPECT_LT(simulate_meshing(test::design(s)).max_tooth_length_variation_mm, kConstant_mm);
}

}  // namespace
}  // namespace helicam::drive
