// plan_rough: layers from the blank to the target, rings riding max(floor, target) exactly to the chord tolerance,
// entries and steps that stay connected, options and parts refused with their keys.

#include "helicam/toolpath/rough.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "helicam/core/error.hpp"
#include "helicam/core/units.hpp"
#include "helicam/toolpath/drop_cutter.hpp"
#include "support.hpp"

namespace helicam::toolpath {
namespace {

Tool end_mill(ToolShape shape, double R, double r = 0.0) {
  Tool t = test::ball(R);
  t.shape = shape;
  t.corner_radius_mm = r;
  return t;
}

/// An annulus blank over the part's radii, `above_mm` over its highest point.
surface::Stock blank_over(const surface::PartFaces& part, double above_mm) {
  const surface::PartExtent e = surface::part_extent(part);
  surface::Stock s;
  s.r_inner_mm = e.r_inner_mm;
  s.r_outer_mm = e.r_outer_mm;
  s.z_min_mm = e.z_min_mm;
  s.z_max_mm = e.z_max_mm + above_mm;
  return s;
}

double design_low(const surface::PartFaces& part) {
  double low = 1e300;
  for (const surface::Flank& f : part.flanks) {
    if (f.surface.outward != 1) continue;
    for (int k = 0; k <= 100; ++k) {
      low = std::min(low, f.surface.z_at(f.surface.domain.phi_min_rad +
                                         (f.surface.domain.phi_max_rad - f.surface.domain.phi_min_rad) * k / 100.0));
    }
  }
  return low;
}

struct Planned {
  surface::PartFaces part;
  Tool tool;
  RoughOptions options;
  surface::Stock stock;
  RoughPlan plan;
};

Planned rough_cam(const Tool& tool, double blank_above_mm = 1.0) {
  Planned p;
  p.part = test::cam(helicam::test::d2());
  p.tool = tool;
  p.options.stepdown_mm = 2.5;
  p.options.stock_to_leave_mm = 0.2;
  p.options.chord_tolerance_mm = 2e-3;
  p.stock = blank_over(p.part, blank_above_mm);
  p.plan = plan_rough(p.part, p.stock, p.tool, p.options);
  return p;
}

TEST(Rough, LayersGoEvenlyFromTheBlankToTheTargetAndRingsCoverTheFace) {
  const Planned p = rough_cam(end_mill(ToolShape::Flat, 2.0));
  const std::vector<double>& layers = p.plan.layer_tip_z_mm;
  ASSERT_GE(layers.size(), 3u);
  const double top = p.stock.z_max_mm, low = design_low(p.part) + p.options.stock_to_leave_mm;
  EXPECT_NEAR(layers.back(), low, 1e-12);  // the last layer can touch the target everywhere
  double previous = top;
  for (const double f : layers) {
    EXPECT_LE(previous - f, p.options.stepdown_mm + 1e-12);
    EXPECT_NEAR(previous - f, (top - low) / static_cast<double>(layers.size()), 1e-9);
    previous = f;
  }
  const std::vector<double>& rings = p.plan.ring_radii_mm;
  EXPECT_NEAR(rings.front(), p.part.r_outer_mm, 1e-12);
  EXPECT_NEAR(rings.back(), p.part.r_inner_mm, 1e-12);
  for (std::size_t j = 1; j < rings.size(); ++j) EXPECT_LE(rings[j - 1] - rings[j], 0.4 * 4.0 + 1e-12);
  EXPECT_EQ(p.plan.stepover_mm, 0.4 * 4.0);
}

TEST(Rough, EveryPoseAndEveryScrewPieceRidesTheFloorOrTheTargetWithinTheChordTolerance) {
  for (const Tool& t : {end_mill(ToolShape::Flat, 2.0), end_mill(ToolShape::Bull, 2.0, 0.5), test::ball(2.0)}) {
    const Planned p = rough_cam(t);
    const Toolpath& path = p.plan.path;
    const Tool grown = grown_tool(t, p.options.stock_to_leave_mm);
    const double corner = corner_radius_of(t);
    ASSERT_EQ(path.moves.size() + 1, path.poses.size());
    std::size_t screws = 0, checked = 0;
    for (std::size_t i = 0; i + 1 < path.poses.size(); ++i) {
      const Pose& a = path.poses[i];
      const Pose& b = path.poses[i + 1];
      EXPECT_GT((b.center_mm - a.center_mm).norm(), 1e-9) << i;  // no repeated pose
      EXPECT_EQ(a.axis, Eigen::Vector3d::UnitZ());
      const auto* screw = std::get_if<ScrewMove>(&path.moves[i]);
      if (!screw) continue;
      ++screws;
      const PassInfo& pass = path.passes[static_cast<std::size_t>(b.pass)];
      // The floor under this move: a ramp's falls linearly over its turn, a ring's is its layer's.
      for (int k = 0; k <= 8; ++k) {
        const Pose q = screw_pose(a, *screw, screw->angle_rad * k / 8.0);
        EXPECT_NEAR(std::hypot(q.center_mm.x(), q.center_mm.y()), pass.r_mm, 1e-9);
        const auto target = drop_cutter(p.part, q.center_mm.x(), q.center_mm.y(), grown);
        ASSERT_TRUE(target.has_value());
        // Never below the target by more than the chord tolerance; on the target or the floor otherwise.
        EXPECT_GE(q.center_mm.z(), target->center_mm.z() - p.options.chord_tolerance_mm) << shape_name(t.shape) << " " << i;
        EXPECT_GE(q.center_mm.z() - corner, p.plan.layer_tip_z_mm.back() - 1e-9);
        if (k == 0 || k == 8) {  // a pose: exactly on the target, or on the floor above it
          const Pose& end = k == 0 ? a : b;
          const bool on_target = std::abs(end.center_mm.z() - target->center_mm.z()) < 1e-9;
          EXPECT_TRUE(on_target || ((end.flags & kFlagNoContact) && end.center_mm.z() > target->center_mm.z())) << i;
          ++checked;
        }
      }
    }
    EXPECT_GT(screws, 100u);
    EXPECT_GT(checked, 200u);
    EXPECT_EQ(path.poses.front().feed, FeedKind::Rapid);
    EXPECT_GT(path.poses.front().center_mm.z() - corner, p.stock.z_max_mm);  // the first pose is above the blank
    EXPECT_EQ(path.poses.back().feed, FeedKind::Retract);
    EXPECT_GT(path.poses.back().center_mm.z() - corner, p.stock.z_max_mm);
  }
}

TEST(Rough, ARingAboveTheTargetIsOneCircleAndAFlankIsOneHelix) {
  const Planned p = rough_cam(end_mill(ToolShape::Flat, 2.0), 3.0);
  const Toolpath& path = p.plan.path;
  // 3 mm of blank over the crests: the first layer's floor lies above the target everywhere, and its rings are whole
  // circles (one screw of 2 pi, pitch 0).
  ASSERT_GT(p.plan.layer_tip_z_mm.front(), surface::part_extent(p.part).z_max_mm + p.options.stock_to_leave_mm);
  std::size_t circles = 0, helices = 0;
  for (std::size_t i = 0; i < path.moves.size(); ++i) {
    const auto* screw = std::get_if<ScrewMove>(&path.moves[i]);
    if (!screw) continue;
    if (std::abs(screw->angle_rad - core::two_pi) < 1e-9 && screw->pitch_mm_per_rad == 0.0) ++circles;
    for (const surface::Flank& f : p.part.flanks) {
      if (std::abs(screw->pitch_mm_per_rad - f.surface.pitch_mm_per_rad) < 1e-9 && screw->angle_rad > 0.2) {
        ++helices;
        break;
      }
    }
  }
  EXPECT_GE(circles, p.plan.ring_radii_mm.size() - 1);
  EXPECT_GT(helices, 10u);  // long stretches riding one flank are one screw of its pitch
}

TEST(Rough, BadOptionsPartsAndBlanksAreRefusedWithTheirKeys) {
  const surface::PartFaces cam = test::cam(helicam::test::d2());
  const Tool flat = end_mill(ToolShape::Flat, 2.0);
  const surface::Stock stock = blank_over(cam, 1.0);
  const auto key_of = [&](const surface::PartFaces& part, const surface::Stock& s, const Tool& t, const RoughOptions& o) {
    try {
      plan_rough(part, s, t, o);
    } catch (const core::InvalidInput& e) {
      return e.diagnostics().front().key;
    }
    return std::string("accepted");
  };
  RoughOptions o;
  o.stepdown_mm = 0.0;
  EXPECT_EQ(key_of(cam, stock, flat, o), "rough.stepdown_mm");
  o = RoughOptions{};
  o.stepover_fraction = 1.5;
  EXPECT_EQ(key_of(cam, stock, flat, o), "rough.stepover_fraction");
  o = RoughOptions{};
  o.stock_to_leave_mm = -0.1;
  EXPECT_EQ(key_of(cam, stock, flat, o), "rough.stock_to_leave_mm");
  Tool bad = flat;
  bad.corner_radius_mm = 0.5;
  EXPECT_EQ(key_of(cam, stock, bad, RoughOptions{}), "tool.corner_radius_mm");
  const surface::PartFaces tooth = surface::tooth_end_faces(helicam::test::d2(), surface::ToothEnd::Front);
  EXPECT_EQ(key_of(tooth, blank_over(tooth, 1.0), flat, RoughOptions{}), "part");
  surface::Stock low = stock;
  low.z_max_mm = design_low(cam) - 1.0;
  EXPECT_EQ(key_of(cam, low, flat, RoughOptions{}), "stock");
}

TEST(Rough, TheGrownToolKeepsTheCLPoint) {
  const Tool flat = end_mill(ToolShape::Flat, 2.0);
  const Tool g = grown_tool(flat, 0.2);
  EXPECT_EQ(g.shape, ToolShape::Bull);  // a flat end grown by s has a corner of s
  EXPECT_DOUBLE_EQ(g.radius_mm, 2.2);
  EXPECT_DOUBLE_EQ(corner_radius_of(g), 0.2);
  EXPECT_EQ(grown_tool(flat, 0.0).shape, ToolShape::Flat);
  const Tool bull = grown_tool(end_mill(ToolShape::Bull, 2.0, 0.5), 0.2);
  EXPECT_DOUBLE_EQ(corner_radius_of(bull), 0.7);
  EXPECT_DOUBLE_EQ(corner_radius_of(grown_tool(test::ball(2.0), 0.2)), 2.2);
  // The grown end's lower surface is the real end's offset by s: at every distance from the axis (within R) the
  // depth below the CL point grows by the offset of the profile.
  for (double e = 0.0; e <= 2.0; e += 0.05) {
    const double real = end_depth_mm(flat, e);
    const double grown = end_depth_mm(g, e);
    EXPECT_NEAR(grown, real + 0.2, 1e-12) << e;  // within the flat bottom, straight below
  }
}

}  // namespace
}  // namespace helicam::toolpath
