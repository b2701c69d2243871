#include "helicam/toolpath/tool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace helicam::toolpath {
namespace {

bool has_key(const std::vector<core::Diagnostic>& v, const std::string& key) {
  return std::any_of(v.begin(), v.end(), [&](const core::Diagnostic& d) { return d.key == key; });
}

TEST(Tool, DefaultsAreValid) { EXPECT_TRUE(validate(Tool{}).empty()); }

TEST(Tool, BadFieldsNameTheirKeys) {
  Tool t;
  t.radius_mm = 0.0;
  EXPECT_TRUE(has_key(validate(t), "radius_mm"));
  t.radius_mm = -1.0;
  EXPECT_TRUE(has_key(validate(t), "radius_mm"));
  t = Tool{};
  t.neck_radius_mm = 1.2;  // wider than the ball
  EXPECT_TRUE(has_key(validate(t), "neck_radius_mm"));
  t = Tool{};
  t.flute_length_mm = 0.5;
  EXPECT_TRUE(has_key(validate(t), "flute_length_mm"));
  t = Tool{};
  t.taper_angle_rad = 1.0;
  EXPECT_TRUE(has_key(validate(t), "taper_angle_rad"));
  t = Tool{};
  t.shank_radius_mm = 0.5;
  EXPECT_TRUE(has_key(validate(t), "shank_radius_mm"));
  t = Tool{};
  t.holder.push_back({-1.0, 5.0, 5.0});
  EXPECT_TRUE(has_key(validate(t), "holder[1].length_mm"));
}

TEST(Tool, TaperedBallAllowsAWiderNeck) {
  Tool t;
  t.radius_mm = 0.3;
  t.neck_radius_mm = 0.6;
  t.flute_length_mm = 4.0;
  EXPECT_TRUE(has_key(validate(t), "neck_radius_mm"));
  t.taper_angle_rad = 0.1;  // cone tangent to the ball, growing to ~0.66 mm at the flute top
  EXPECT_TRUE(validate(t).empty());
  // Tangent circle: axial R (1 + sin tau), radius R cos tau; continuous there.
  const double zt = taper_tangent_height_mm(t);
  EXPECT_NEAR(cutting_radius_mm(t, zt), 0.3 * std::cos(0.1), 1e-12);
  EXPECT_NEAR(cutting_radius_mm(t, zt - 1e-9), cutting_radius_mm(t, zt + 1e-9), 1e-8);
  EXPECT_NEAR(cutting_radius_mm(t, 4.0), 0.3 * std::cos(0.1) + (4.0 - zt) * std::tan(0.1), 1e-12);
  const std::vector<ToolSection> env = envelope(t);
  ASSERT_GE(env.size(), 5u);
  EXPECT_EQ(env.front().part, ToolPart::End);
  EXPECT_NEAR(env.back().z_end_mm, overall_length_mm(t), 1e-12);
}

}  // namespace
}  // namespace helicam::toolpath
