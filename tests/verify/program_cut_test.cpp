// A program's cut of the material model in program order: its rapids meet no material, checked against the material
// present when each runs; and a model carried to a finer grid.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "../support/designs.hpp"
#include "helicam/verify/program_cut.hpp"
#include "helicam/verify/simulation.hpp"

namespace helicam::verify {
namespace {

toolpath::Tool ball(double R) {
  toolpath::Tool t;
  t.radius_mm = R;
  t.flute_length_mm = 2.0 * R;
  t.neck_radius_mm = 0.9 * R;
  t.shank_radius_mm = R;
  t.holder.clear();
  return t;
}

/// A window of the D2 cam's face around (40, 0).
SimulationOptions window(double cell_mm) {
  SimulationOptions o;
  o.cell_mm = cell_mm;
  o.region = Region{36.0, 44.0, -4.0, 4.0};
  return o;
}

/// The cam's blank, faced flat at z = 7 (1 mm above the crests).
HeightField blank_of(const surface::PartFaces& cam, const SimulationOptions& o) {
  surface::Stock blank;
  blank.r_inner_mm = 28.0;
  blank.r_outer_mm = 47.0;
  blank.z_min_mm = -10.0;
  blank.z_max_mm = 7.0;
  return make_blank(cam, blank, o);
}

/// Positions from a to b, `n` steps.
std::vector<ToolPosition> line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int n) {
  std::vector<ToolPosition> out;
  for (int k = 0; k <= n; ++k) out.push_back({a + (b - a) * (static_cast<double>(k) / n), Eigen::Vector3d::UnitZ()});
  return out;
}

/// The highest stock along y = 0 of the window.
double top_of(const HeightField& f) {
  double top = -1e300;
  for (const double z : f.z_mm) {
    if (!std::isnan(z)) top = std::max(top, z);
  }
  return top;
}

TEST(ProgramCut, ARapidIsCheckedAgainstTheMaterialPresentWhenItRuns) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  const SimulationOptions o = window(0.05);
  const toolpath::Tool tool = ball(1.0);
  const HeightField stock = blank_of(cam, o);
  const double top = top_of(stock);
  ASSERT_EQ(top, 7.0);
  // A feed slot across the window 0.5 mm below the top of the stock, and a rapid along the slot's middle 0.2 mm higher
  // (the ball's bottom 0.3 mm into the stock the slot has not cut yet).
  const double z = top - 0.5 + 1.0;  // CL (ball centre)
  ProgramMotion motion;
  motion.positions = line({36.5, 0.0, z}, {43.5, 0.0, z}, 140);
  RapidMotion rapid;
  rapid.block = 7;
  rapid.positions = line({37.0, 0.0, z + 0.2}, {43.0, 0.0, z + 0.2}, 60);

  // After the slot: clear (the material around the slot's centre line is gone), and checked in order.
  ProgramMotion after = motion;
  rapid.after = after.positions.size();
  after.rapids.push_back(rapid);
  HeightField cut_after = stock;
  const ProgramCut clean = cut_program(cut_after, tool, after, o, 1e-3);
  EXPECT_TRUE(clean.rapid_hits.empty());
  EXPECT_EQ(clean.rapids_checked_in_order, 1u);  // the stock before the program does meet it

  // Before the slot: the ball's bottom is 0.3 mm into the stock.
  ProgramMotion before = motion;
  rapid.after = 0;
  before.rapids.push_back(rapid);
  HeightField cut_before = stock;
  const ProgramCut hit = cut_program(cut_before, tool, before, o, 1e-3);
  ASSERT_EQ(hit.rapid_hits.size(), 1u);
  EXPECT_EQ(hit.rapid_hits[0].block, 7u);
  EXPECT_NEAR(hit.rapid_hits[0].depth_mm, 0.3, 1e-6);

  // The feeds cut the same whatever the rapids: the model equals cut's of the feeds alone.
  HeightField reference = stock;
  cut(reference, tool, motion.positions, o);
  for (std::size_t i = 0; i < reference.z_mm.size(); ++i) {
    if (std::isnan(reference.z_mm[i])) continue;
    ASSERT_EQ(cut_after.z_mm[i], reference.z_mm[i]) << i;
    ASSERT_EQ(cut_before.z_mm[i], reference.z_mm[i]) << i;
  }
  EXPECT_LT(top_of(reference), top + 1e-12);

  // A rapid above all the stock needs no check in order, and the tolerance is a real bound: 0.3 mm allowed is clear.
  ProgramMotion high = motion;
  high.rapids.push_back({0, 3, line({37.0, 0.0, top + 1.5}, {43.0, 0.0, top + 1.5}, 60)});
  HeightField cut_high = stock;
  EXPECT_EQ(cut_program(cut_high, tool, high, o, 1e-3).rapids_checked_in_order, 0u);
  HeightField cut_allowed = stock;
  EXPECT_TRUE(cut_program(cut_allowed, tool, before, o, 0.31).rapid_hits.empty());
}

TEST(ProgramCut, PenetrationLeavesTheStockAsItIs) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  const SimulationOptions o = window(0.05);
  const HeightField stock = blank_of(cam, o);
  const double top = top_of(stock);
  const std::vector<ToolPosition> down = line({40.0, 0.0, top + 1.0}, {40.0, 0.0, top}, 10);
  const HeightField copy = stock;
  const std::vector<float> depth = penetration(stock, ball(1.0), down);
  ASSERT_EQ(depth.size(), down.size());
  EXPECT_EQ(depth.front(), 0.0f);
  EXPECT_NEAR(depth.back(), 1.0f, 1e-6f);  // the ball's bottom a full radius below the flat top
  for (std::size_t k = 1; k < depth.size(); ++k) EXPECT_GE(depth[k], depth[k - 1]);
  for (std::size_t i = 0; i < stock.z_mm.size(); ++i) {
    if (!std::isnan(stock.z_mm[i])) {
      ASSERT_EQ(stock.z_mm[i], copy.z_mm[i]);
    }
  }
}

TEST(ProgramCut, AModelCarriedToAFinerGridKeepsItsHeightsAndInterpolatesBetweenThem) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  SimulationOptions coarse;
  coarse.cell_mm = 0.2;
  coarse.stock_allowance_mm = 0.3;
  const HeightField model = make_stock(cam, coarse);
  SimulationOptions fine = coarse;
  fine.cell_mm = 0.1;  // every other fine cell centre is a coarse one
  const HeightField carried = resample(model, cam, fine);
  ASSERT_GT(carried.axis_cell, 0);  // both grids centred on the part axis
  int compared = 0;
  for (int iy = 0; iy < model.ny; ++iy) {
    for (int ix = 0; ix < model.nx; ++ix) {
      const double z = model.z_mm[static_cast<std::size_t>(iy) * model.nx + ix];
      const int fx = carried.axis_cell + 2 * (ix - model.axis_cell), fy = carried.axis_cell + 2 * (iy - model.axis_cell);
      if (std::isnan(z) || fx < 0 || fy < 0 || fx >= carried.nx || fy >= carried.ny) continue;
      const double c = carried.z_mm[static_cast<std::size_t>(fy) * carried.nx + fx];
      if (std::isnan(c)) continue;
      ASSERT_NEAR(c, z, 1e-12);
      ++compared;
    }
  }
  EXPECT_GT(compared, 10000);
  // Between cell centres, within the design's own bilinear error of the stock there (a smooth surface: its curvature
  // times the cell squared over 8, far below 10 um at 0.2 mm cells), and never NaN inside the face.
  const HeightField exact = make_stock(cam, fine);
  double worst = 0.0;
  for (std::size_t i = 0; i < exact.z_mm.size(); ++i) {
    if (std::isnan(exact.z_mm[i])) continue;
    ASSERT_FALSE(std::isnan(carried.z_mm[i])) << i;
    const double r = exact.center_of(static_cast<int>(i % exact.nx), static_cast<int>(i / exact.nx)).norm();
    if (r > cam.r_inner_mm + 0.5 && r < cam.r_outer_mm - 0.5) worst = std::max(worst, std::abs(carried.z_mm[i] - exact.z_mm[i]));
  }
  EXPECT_LT(worst, 0.06);  // the crest and root edges: a crease within one coarse cell
}

toolpath::Tool flat(double R) {
  toolpath::Tool t = ball(R);
  t.shape = toolpath::ToolShape::Flat;
  return t;
}

TEST(ProgramCut, AStraightPlungeAndAFullSlotAreMeasuredAsSuchAndARampIsNoPlunge) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  SimulationOptions o = window(0.02);
  o.measure_engagement = true;
  const toolpath::Tool tool = flat(1.0);
  // Down 0.5 mm into the flat top at z = 7, then a slot 3 mm long at that depth (the tip is the CL point).
  std::vector<ToolPosition> p = line({38.0, 0.0, 7.5}, {38.0, 0.0, 6.5}, 100);
  const std::vector<ToolPosition> slot = line({38.0, 0.0, 6.5}, {41.0, 0.0, 6.5}, 300);
  p.insert(p.end(), slot.begin() + 1, slot.end());
  HeightField stock = blank_of(cam, o);
  const CutStats stats = cut(stock, tool, p, o);
  EXPECT_NEAR(stats.max_plunge_mm, 0.5, 0.011);            // the descent while cutting, to a step
  EXPECT_NEAR(stats.steepest_descent_rad, std::numbers::pi / 2.0, 1e-12);
  EXPECT_NEAR(stats.max_axial_engagement_mm, 0.5, 1e-9);   // the slot's depth
  EXPECT_NEAR(stats.max_radial_engagement_mm, 2.0, 0.05);  // a full slot: the diameter, to the grid's resolution
  // A second pass beside it, 0.8 mm over, its front within the slot's straight part: the strip it adds is 0.8 mm wide.
  std::vector<ToolPosition> beside = line({38.0, 0.8, 6.5}, {40.0, 0.8, 6.5}, 200);
  const CutStats second = cut(stock, tool, beside, o);
  EXPECT_NEAR(second.max_radial_engagement_mm, 0.8, 0.045);
  EXPECT_NEAR(second.max_axial_engagement_mm, 0.5, 1e-9);
  // The same depth reached by a ramp of 3 degrees is no plunge, and its width is the diameter again.
  const double run = 0.5 / std::tan(3.0 * std::numbers::pi / 180.0);
  const std::vector<ToolPosition> ramp = line({36.1, -2.0, 7.0}, {36.1, -2.0 + run, 6.5}, 2000);
  SimulationOptions wide = o;
  wide.region = Region{34.0, 46.0, -4.0, 8.0};
  HeightField big = blank_of(cam, wide);
  const CutStats ramped = cut(big, tool, ramp, wide);
  EXPECT_EQ(ramped.max_plunge_mm, 0.0);
  EXPECT_NEAR(ramped.steepest_descent_rad, 3.0 * std::numbers::pi / 180.0, 1e-9);
  EXPECT_GT(ramped.cutting_positions, 1000u);
  EXPECT_NEAR(ramped.max_radial_engagement_mm, 2.0, 0.1);
}

}  // namespace
}  // namespace helicam::verify
