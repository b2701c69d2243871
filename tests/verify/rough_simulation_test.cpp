// The face roughing simulated on the blank: nowhere below the target, and above what the tool can reach by no more
// than the cusps between rings.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "../support/designs.hpp"
#include "../support/rough.hpp"
#include "helicam/toolpath/drop_cutter.hpp"
#include "helicam/toolpath/rough.hpp"
#include "helicam/verify/positions.hpp"
#include "helicam/verify/simulation.hpp"

namespace helicam::verify {
namespace {

toolpath::Tool end_mill(toolpath::ToolShape shape, double R, double r = 0.0) {
  toolpath::Tool t;
  t.shape = shape;
  t.radius_mm = R;
  t.corner_radius_mm = r;
  t.flute_length_mm = 10.0;
  t.neck_radius_mm = 0.9 * R;
  t.shank_radius_mm = R;
  t.holder.clear();
  return t;
}

/// The window of the cam the test simulates: r 30..45 over angles 0.3..0.9 rad (more than a wave's working flank).
SimulationOptions window() {
  SimulationOptions o;
  o.cell_mm = 0.05;
  o.region = Region{30.0 * std::cos(0.9), 45.0 * std::cos(0.3), 30.0 * std::sin(0.3), 45.0 * std::sin(0.9)};
  return o;
}

double distance_to_design(const surface::PartFaces& part, const Eigen::Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const surface::Flank& f : part.flanks) d = std::min(d, f.surface.closest_point(p).distance_mm);
  return d;
}

TEST(RoughSimulation, TheRoughedCamIsNowhereBelowTheTargetAndNoHigherThanTheToolCanReachBeyondTheRingCusps) {
  for (const toolpath::Tool& tool :
       {end_mill(toolpath::ToolShape::Flat, 2.0), end_mill(toolpath::ToolShape::Bull, 2.0, 0.5)}) {
    const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
    const surface::Stock blank = test::blank_over(cam, 1.0);
    toolpath::RoughOptions ro;
    ro.stepdown_mm = 2.5;
    ro.stock_to_leave_mm = 0.2;
    ro.chord_tolerance_mm = 2e-3;
    const toolpath::RoughPlan plan = toolpath::plan_rough(cam, blank, tool, ro);
    SimulationOptions o = window();
    o.measure_engagement = true;
    HeightField rough = make_blank(cam, blank, o);
    const CutStats stats = cut(rough, tool, positions_along(plan.path, 0.02), o);
    // Every position takes at most a layer's depth along the axis: the layers' promise, seen in the material.
    const double layer = plan.layer_tip_z_mm.front() - plan.layer_tip_z_mm[1];
    EXPECT_LE(stats.max_axial_engagement_mm, layer + 1e-6) << toolpath::shape_name(tool.shape);
    EXPECT_GT(stats.max_axial_engagement_mm, 0.5 * layer) << toolpath::shape_name(tool.shape);  // a whole layer deep
    EXPECT_GT(stats.cutting_positions, 1000u);

    // What the tool can reach at best: CL points on the target over a raster three times finer than the rings.
    const toolpath::Tool grown = toolpath::grown_tool(tool, ro.stock_to_leave_mm);
    std::vector<ToolPosition> raster;
    for (double rho = cam.r_inner_mm; rho <= cam.r_outer_mm + 1e-9; rho += plan.stepover_mm / 3.0) {
      for (double phi = 0.2; phi <= 1.0; phi += 0.01 / rho) {
        const auto c = toolpath::drop_cutter(cam, rho * std::cos(phi), rho * std::sin(phi), grown);
        ASSERT_TRUE(c.has_value());
        raster.push_back({c->center_mm, Eigen::Vector3d::UnitZ()});
      }
    }
    HeightField ideal = make_blank(cam, blank, o);
    cut(ideal, tool, raster, o);

    // The cusp a ring leaves beside it on a flank of slope q = |p| / rho (the rulings are level): a point d beside the
    // ring is last cut where the grown footprint's edge reaches it, sqrt(R'^2 - d^2) instead of R' along the ring, so
    // it stands at most q (R' - sqrt(R'^2 - (w/2)^2)) above what a ring through it would leave. The flat bottom
    // overlaps from ring to ring (w <= 2 (R - r)), so the corner adds no radial cusp.
    double q = 0.0;
    for (const surface::Flank& f : cam.flanks) q = std::max(q, std::abs(f.surface.pitch_mm_per_rad) / cam.r_inner_mm);
    const double Rg = grown.radius_mm, half = 0.5 * plan.stepover_mm;
    ASSERT_LE(plan.stepover_mm, 2.0 * (tool.radius_mm - toolpath::corner_radius_of(tool)));
    const double cusp = q * (Rg - std::sqrt(Rg * Rg - half * half));
    const TargetDeviation target = deviation_from_target(rough, cam, ro.stock_to_leave_mm);
    double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
    std::size_t cells = 0;
    for (int iy = 0; iy < rough.ny; ++iy) {
      for (int ix = 0; ix < rough.nx; ++ix) {
        const std::size_t i = static_cast<std::size_t>(iy) * rough.nx + ix;
        if (std::isnan(rough.z_mm[i])) continue;
        const Eigen::Vector2d c = rough.center_of(ix, iy);
        const double phi = std::atan2(c.y(), c.x());
        if (phi < 0.3 || phi > 0.9) continue;  // the raster's edges
        ++cells;
        const double d = distance_to_design(cam, {c.x(), c.y(), rough.z_mm[i]});
        // deviation_from_target measures the same on its neighbouring flanks (float per cell).
        ASSERT_NEAR(target.deviation_mm[i], d - ro.stock_to_leave_mm, 1e-6) << ix << " " << iy;
        lowest = std::min(lowest, d - ro.stock_to_leave_mm);
        highest = std::max(highest, rough.z_mm[i] - ideal.z_mm[i]);
        ASSERT_GE(d, ro.stock_to_leave_mm - ro.chord_tolerance_mm) << ix << " " << iy;
        ASSERT_LE(rough.z_mm[i], ideal.z_mm[i] + cusp + 1e-3) << ix << " " << iy;
      }
    }
    EXPECT_GT(cells, 100000u);
    EXPECT_LT(lowest, 1e-3);  // the roughing reaches the target: it is not merely high everywhere
    EXPECT_LE(target.min_mm, lowest + 1e-9);  // over the whole window (the test's cells are a part of it)
    EXPECT_GE(target.min_mm, -ro.chord_tolerance_mm);
    RecordProperty(toolpath::shape_name(tool.shape) + "_cusp_bound_um", std::to_string(cusp * 1e3));
    RecordProperty(toolpath::shape_name(tool.shape) + "_highest_above_reach_um", std::to_string(highest * 1e3));
  }
}

TEST(RoughSimulation, ARoughedToothEndIsNowhereBelowTheTargetAndCutToItUpToItsSides) {
  for (const surface::ToothEnd end : {surface::ToothEnd::Front, surface::ToothEnd::Rear}) {
    const toolpath::Tool tool = end_mill(toolpath::ToolShape::Flat, 2.0);
    const surface::PartFaces tooth = surface::tooth_end_faces(test::d2(), end);
    const surface::Stock blank = test::blank_over(tooth, 1.0);
    toolpath::RoughOptions ro;
    ro.stepdown_mm = 0.3;
    ro.stock_to_leave_mm = 0.2;
    ro.chord_tolerance_mm = 2e-3;
    const toolpath::RoughPlan plan = toolpath::plan_rough(tooth, blank, tool, ro);
    // The whole wedge: its sector r 30..45 over its angular extent, and a cell beyond.
    SimulationOptions o;
    o.cell_mm = 0.05;
    o.measure_engagement = true;
    const double half = 0.5 * (tooth.phi_end_rad - tooth.phi_begin_rad);
    o.region = Region{tooth.r_inner_mm * std::cos(half) - 0.1, tooth.r_outer_mm + 0.1,
                      -tooth.r_outer_mm * std::sin(half) - 0.1, tooth.r_outer_mm * std::sin(half) + 0.1};
    HeightField rough = make_blank(tooth, blank, o);
    const CutStats stats = cut(rough, tool, positions_along(plan.path, 0.02), o);
    const double layer = plan.layer_tip_z_mm.front() - plan.layer_tip_z_mm[1];
    // No cut deeper than a layer, ramps included; plus what a screw piece may leave above its exact curve where a
    // pass goes from its floor onto the target (a chord over the kink, within the chord tolerance), which the next
    // layer takes with it.
    EXPECT_LE(stats.max_axial_engagement_mm, layer + ro.chord_tolerance_mm);
    EXPECT_GT(stats.max_axial_engagement_mm, 0.5 * layer);

    // Nowhere below the target; the flat bottom leaves at most the cusp between rings on the wedge's flanks (slope
    // q = |p| / rho along the arcs, level across them) above it, up to the sides: the arcs run past them.
    const TargetDeviation target = deviation_from_target(rough, tooth, ro.stock_to_leave_mm);
    EXPECT_GT(target.cells, 20000u);
    EXPECT_GE(target.min_mm, -ro.chord_tolerance_mm);
    EXPECT_LT(target.min_mm, 1e-3);  // it reaches the target
    double q = 0.0;
    for (const surface::Flank& f : tooth.flanks) q = std::max(q, std::abs(f.surface.pitch_mm_per_rad) / tooth.r_inner_mm);
    const double Rg = tool.radius_mm + ro.stock_to_leave_mm, w = 0.5 * plan.stepover_mm;
    const double cusp = q * (Rg - std::sqrt(Rg * Rg - w * w));
    EXPECT_LE(target.max_mm, cusp + 0.01) << "at " << target.max_xy.transpose();
    const std::string name = end == surface::ToothEnd::Front ? "front" : "rear";
    RecordProperty(name + "_max_left_um", std::to_string(target.max_mm * 1e3));
    RecordProperty(name + "_cusp_bound_um", std::to_string(cusp * 1e3));
  }
}

}  // namespace
}  // namespace helicam::verify
