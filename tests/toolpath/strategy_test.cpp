#include "helicam/toolpath/strategy.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "helicam/core/units.hpp"
#include "helicam/drive/drive_design.hpp"
#include "support.hpp"

namespace helicam::toolpath {
namespace {

TEST(Strategy, StepoverGoldens) {
  EXPECT_NEAR(scallop_stepover_mm(1.0, 0.002), 0.1264, 5e-5);
  EXPECT_NEAR(scallop_stepover_mm(0.75, 0.002), 0.1095, 5e-5);
  EXPECT_NEAR(scallop_stepover_mm(0.3, 0.002), 0.0692, 5e-5);
}

TEST(Strategy, D1GearCrestGoldens) {
  const auto part = test::gear(helicam::test::d1());
  for (const EdgeFlanks& e : flank_edges(part)) {
    if (!e.convex) continue;
    const double g = crest_normal_turn_rad(part, e, 30.0);
    EXPECT_NEAR(core::rad_to_deg(g), 137.1, 0.05);
    EXPECT_NEAR(pivot_chord_gouge_mm(g, 0.3), 0.190, 0.0005);
    EXPECT_EQ(pivot_substeps(g, 0.3, 0.001), 15);
    EXPECT_LE(pivot_chord_gouge_mm(g / 15, 0.3), 0.001);
    EXPECT_GT(pivot_chord_gouge_mm(g / 14, 0.3), 0.001);
  }
}

TEST(Strategy, WholeFacePassPivotsAtCrestsAndLinksAtRoots) {
  const auto part = test::gear(helicam::test::d1());
  const PassChain c = helix_pass_whole_face(part, 30.0, 0.3, 0.001);
  ASSERT_FALSE(c.poses.empty());
  int screws = 0;
  int pivots = 0;
  for (const Move& m : c.moves) screws += std::holds_alternative<ScrewMove>(m) ? 1 : 0;
  for (const Pose& p : c.poses) pivots += (p.flags & kFlagCrestPivot) ? 1 : 0;
  EXPECT_EQ(screws, static_cast<int>(part.flanks.size()));
  EXPECT_EQ(pivots, 40 * 14);  // 15 chords = 14 interior pivot poses per crest
  // Every pivot chord stays within the chord tolerance of the crest point's sphere.
  for (std::size_t i = 0; i + 1 < c.poses.size(); ++i) {
    if (std::holds_alternative<ScrewMove>(c.moves[i])) continue;
    const Pose& a = c.poses[i];
    const Pose& b = c.poses[i + 1];
    if ((a.contact_mm - b.contact_mm).norm() > 1e-12) continue;
    const double mid = (0.5 * (a.center_mm + b.center_mm) - a.contact_mm).norm();
    EXPECT_GE(mid, 0.3 - 0.001 - 1e-12);
  }
}

}  // namespace
}  // namespace helicam::toolpath
