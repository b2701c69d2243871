#include "helicam/drive/design_summary.hpp"

#include <gtest/gtest.h>

#include "../support/designs.hpp"

namespace helicam::drive {
namespace {

TEST(DesignSummary, D2) {
  const DesignSummary s = summarize(test::d2());
  EXPECT_LT(s.product_rule_max_rel_error, 1e-12);
  EXPECT_DOUBLE_EQ(s.angle_rows[0].r_mm, 30.0);
  EXPECT_DOUBLE_EQ(s.angle_rows[1].r_mm, 37.5);
  EXPECT_DOUBLE_EQ(s.angle_rows[2].r_mm, 45.0);
  EXPECT_LT(s.meshing.max_tooth_length_variation_mm, 1e-9);
  EXPECT_EQ(s.meshing.steps, 3600);
  EXPECT_NEAR(s.slot_wall_at_R_a_mm / s.slot_wall_at_R_f_mm, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(s.ratios.gear_fixed, -19.0);
}

}  // namespace
}  // namespace helicam::drive
