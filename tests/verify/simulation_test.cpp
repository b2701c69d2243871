#include "helicam/verify/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "../support/designs.hpp"
#include "helicam/core/error.hpp"
#include "helicam/core/units.hpp"
#include "helicam/toolpath/drop_cutter.hpp"
#include "helicam/toolpath/plan.hpp"
#include "helicam/toolpath/tool.hpp"
#include "helicam/verify/positions.hpp"

namespace helicam::verify {
namespace {

toolpath::Tool ball(double R) {
  toolpath::Tool t;
  t.radius_mm = R;
  t.flute_length_mm = 2.0 * R;
  t.neck_radius_mm = 0.9 * R;
  t.neck_length_mm = 5.0;
  t.shank_radius_mm = R;
  t.holder.clear();
  return t;
}

/// Ball positions on a helix of contact radius r over a flank, offset along the normal by R - depth.
std::vector<ToolPosition> helix(const surface::HelicoidFlank& f, double r, double R, double depth, double phi0,
                                double phi1, double step) {
  std::vector<ToolPosition> out;
  const int n = static_cast<int>(std::ceil((phi1 - phi0) * r / step));
  for (int k = 0; k <= n; ++k) {
    const double phi = phi0 + (phi1 - phi0) * k / n;
    out.push_back({f.point(r, phi) + (R - depth) * f.normal(r, phi), Eigen::Vector3d::UnitZ()});
  }
  return out;
}

/// Fine cells over the window around the flank patch the tests cut (r 33.5..36.5, phi 0.4..0.75).
SimulationOptions coarse() {
  SimulationOptions o;
  o.cell_mm = 0.01;
  o.stock_allowance_mm = 0.02;
  o.region = Region{33.5 * std::cos(0.75), 36.5 * std::cos(0.4), 33.5 * std::sin(0.4), 36.5 * std::sin(0.75)};
  return o;
}

/// Band: cells whose contact lies between radii a and b and angles phi0..phi1 on one flank.
std::vector<CellRegion> band_of(const HeightField& f, const surface::PartFaces& part, int flank, double a, double b,
                                double phi0, double phi1) {
  std::vector<CellRegion> band(f.z_mm.size(), CellRegion::Ignored);
  for (int iy = 0; iy < f.ny; ++iy) {
    for (int ix = 0; ix < f.nx; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * f.nx + ix;
      const Eigen::Vector2d c = f.center_of(ix, iy);
      const double phi = std::atan2(c.y(), c.x());
      const std::optional<CellDesign> design = design_at(part, c);
      if (design && design->flank == flank && c.norm() >= a && c.norm() <= b && phi >= phi0 && phi <= phi1) {
        band[i] = CellRegion::Band;
      }
    }
  }
  return band;
}

TEST(Simulation, APlungeFiveMicronsBelowAFlankIsAFiveMicronGouge) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  const surface::HelicoidFlank& f = cam.flanks[0].surface;
  const double R = 1.0;
  SimulationOptions o = coarse();
  HeightField stock = make_stock(cam, o);
  // One pass at the nominal depth, and a stretch 5 um too deep in its middle.
  std::vector<ToolPosition> p = helix(f, 35.0, R, 0.0, 0.5, 0.6, 0.01);
  const std::vector<ToolPosition> deep = helix(f, 35.0, R, 0.005, 0.54, 0.56, 0.01);
  p.insert(p.end(), deep.begin(), deep.end());
  cut(stock, ball(R), p, o);
  const DeviationReport r = deviation(stock, cam, o);
  EXPECT_NEAR(r.max_gouge_mm, 0.005, 0.0005);
  const double phi = std::atan2(r.worst_gouge_xy.y(), r.worst_gouge_xy.x());
  EXPECT_GT(phi, 0.535);
  EXPECT_LT(phi, 0.565);
}

TEST(Simulation, ATooWideStepoverLeavesTheScallopTheFormulaPredicts) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  const surface::HelicoidFlank& f = cam.flanks[0].surface;
  const double R = 1.0;
  const double s = 0.3;                                 // stepover (flat formula: h = R - sqrt(R^2 - s^2/4))
  const double predicted = R - std::sqrt(R * R - 0.25 * s * s);  // 11.3 um
  SimulationOptions o = coarse();
  HeightField stock = make_stock(cam, o);
  std::vector<ToolPosition> p;
  for (double r = 34.0; r <= 36.0 + 1e-9; r += s) {
    const auto pass = helix(f, r, R, 0.0, 0.45, 0.65, motion_step_mm(R, 1e-5));
    p.insert(p.end(), pass.begin(), pass.end());
  }
  cut(stock, ball(R), p, o);
  const DeviationReport d = deviation(stock, cam, o, band_of(stock, cam, 0, 34.0, 35.8, 0.5, 0.6));  // between the passes
  EXPECT_NEAR(d.max_scallop_mm, predicted, 0.1 * predicted);
  EXPECT_EQ(d.max_gouge_mm, 0.0);
  EXPECT_EQ(d.uncut_band_cells, 0u);
}

TEST(Simulation, TheResultDoesNotDependOnTheThreadCount) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  const auto p = helix(cam.flanks[0].surface, 35.0, 1.0, 0.0, 0.5, 0.7, 0.01);
  const SimulationOptions o = coarse();
  core::Execution one;
  one.threads = 1;
  core::Execution two;
  two.threads = 2;
  HeightField a = make_stock(cam, o, one);
  HeightField b = make_stock(cam, o, two);
  cut(a, ball(1.0), p, o, one);
  cut(b, ball(1.0), p, o, two);
  ASSERT_EQ(a.z_mm.size(), b.z_mm.size());
  for (std::size_t i = 0; i < a.z_mm.size(); ++i) {
    if (std::isnan(a.z_mm[i])) {
      ASSERT_TRUE(std::isnan(b.z_mm[i]));
    } else {
      ASSERT_EQ(a.z_mm[i], b.z_mm[i]) << i;
    }
  }
}

/// The D2 cam's stock over the window of coarse(), and a copy of it before any cut.
struct CamWindow {
  surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  SimulationOptions o = coarse();
  HeightField stock = make_stock(cam, o);
  HeightField before = stock;
};

TEST(Simulation, ABallCutsTheCellsOfItsDiscToItsLowerHemisphereAndNothingElse) {
  CamWindow w;
  const surface::HelicoidFlank& f = w.cam.flanks[0].surface;
  const SimulationOptions& o = w.o;
  HeightField& stock = w.stock;
  const HeightField& before = w.before;
  // Two balls 30 um into the flank, off the cell centres; the neck and shank stay far above the stock.
  const double R = 1.0;
  const std::vector<ToolPosition> p{{f.point(35.0, 0.55) + (R - 0.03) * f.normal(35.0, 0.55) + Eigen::Vector3d(0.0031, -0.0047, 0.0), Eigen::Vector3d::UnitZ()},
                                    {f.point(34.2, 0.62) + (R - 0.03) * f.normal(34.2, 0.62), Eigen::Vector3d::UnitZ()}};
  cut(stock, ball(R), p, o);
  std::size_t changed = 0;
  for (int iy = 0; iy < stock.ny; ++iy) {
    for (int ix = 0; ix < stock.nx; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * stock.nx + ix;
      if (std::isnan(before.z_mm[i])) {
        ASSERT_TRUE(std::isnan(stock.z_mm[i]));
        continue;
      }
      double expected = before.z_mm[i];
      for (const ToolPosition& q : p) {
        const double x = stock.x_of(ix), y = stock.y_of(iy);
        const double e2 = (x - q.center_mm.x()) * (x - q.center_mm.x()) + (y - q.center_mm.y()) * (y - q.center_mm.y());
        if (e2 < R * R) expected = std::min(expected, q.center_mm.z() - std::sqrt(R * R - e2));
      }
      ASSERT_EQ(stock.z_mm[i], expected) << ix << " " << iy;
      if (stock.z_mm[i] != before.z_mm[i]) ++changed;
    }
  }
  EXPECT_GT(changed, 2000u);  // both discs cut (some 3 000 cells each at a depth of 30 um)
}

/// Lowest z on the vertical line through (x, y) of a point within rho of the segment p0 + t a (0 <= t <= L), or +inf:
/// the reference the test below holds the cut to, solved here from the definition (|w - (w.a) a| <= rho with w the
/// point's offset from p0, 0 <= w.a <= L), with no shortcut.
double lowest_in_cylinder(const Eigen::Vector3d& p0, const Eigen::Vector3d& a, double L, double rho, double x, double y) {
  // w(z) = w0 + z e_z: the radial condition is A z^2 + B z + C <= 0, the axial one an interval of z.
  const Eigen::Vector3d w0(x - p0.x(), y - p0.y(), -p0.z());
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d u = w0 - w0.dot(a) * a, v = ez - ez.dot(a) * a;  // radial parts of w0 and e_z
  const double A = v.squaredNorm(), B = 2.0 * u.dot(v), C = u.squaredNorm() - rho * rho;
  const double disc = B * B - 4.0 * A * C;
  if (A < 1e-15 || disc < 0.0) return std::numeric_limits<double>::infinity();  // (the test's axis is tilted)
  double lo = (-B - std::sqrt(disc)) / (2.0 * A), hi = (-B + std::sqrt(disc)) / (2.0 * A);
  const double t0 = -w0.dot(a) / a.z(), t1 = (L - w0.dot(a)) / a.z();  // w.a = 0 and w.a = L
  lo = std::max(lo, std::min(t0, t1));
  hi = std::min(hi, std::max(t0, t1));
  return lo <= hi ? lo : std::numeric_limits<double>::infinity();
}

TEST(Simulation, ATiltedToolCutsWithItsBallAndEveryCylinderAboveIt) {
  CamWindow w;
  const surface::HelicoidFlank& f = w.cam.flanks[0].surface;
  const SimulationOptions& o = w.o;
  HeightField& stock = w.stock;
  const HeightField& before = w.before;
  const double R = 1.0;
  const toolpath::Tool tool = ball(R);
  // Tilted 60 deg, the ball plunged 0.6 mm into the flank: the flute and the neck sweep through the stock beside it.
  const double tilt = core::deg_to_rad(60.0);
  std::vector<ToolPosition> p;
  for (int k = 0; k < 5; ++k) {
    const double phi = 0.52 + 0.02 * k;
    // Tilted toward the part axis in the plane of the axis and the radius (as the 5-axis gear passes tilt).
    p.push_back({f.point(35.0, phi) + (R - 0.6) * f.normal(35.0, phi),
                 Eigen::Vector3d(-std::sin(tilt) * std::cos(phi), -std::sin(tilt) * std::sin(phi), std::cos(tilt))});
  }
  cut(stock, tool, p, o);
  std::size_t by_body = 0;
  for (int iy = 0; iy < stock.ny; ++iy) {
    for (int ix = 0; ix < stock.nx; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * stock.nx + ix;
      if (std::isnan(before.z_mm[i])) continue;
      const double x = stock.x_of(ix), y = stock.y_of(iy);
      double expected = before.z_mm[i];
      double ball_only = before.z_mm[i];
      for (const ToolPosition& q : p) {
        const double e2 = (x - q.center_mm.x()) * (x - q.center_mm.x()) + (y - q.center_mm.y()) * (y - q.center_mm.y());
        if (e2 < R * R) ball_only = std::min(ball_only, q.center_mm.z() - std::sqrt(R * R - e2));
        const Eigen::Vector3d tip = q.center_mm - R * q.axis;
        for (const toolpath::ToolSection& sec : toolpath::envelope(tool)) {
          if (sec.part == toolpath::ToolPart::End || !(sec.z_end_mm > sec.z_begin_mm)) continue;
          expected = std::min(expected, lowest_in_cylinder(tip + sec.z_begin_mm * q.axis, q.axis,
                                                           sec.z_end_mm - sec.z_begin_mm,
                                                           std::max(sec.r_begin_mm, sec.r_end_mm), x, y));
        }
      }
      expected = std::min(expected, ball_only);
      ASSERT_NEAR(stock.z_mm[i], expected, 1e-9) << ix << " " << iy;
      if (expected < ball_only - 1e-6) ++by_body;
    }
  }
  EXPECT_GT(by_body, 1000u);  // the cylinders cut where the ball does not reach: the test sees them
}

toolpath::Tool end_mill(toolpath::ToolShape shape, double R, double r = 0.0) {
  toolpath::Tool t = ball(R);
  t.shape = shape;
  t.corner_radius_mm = r;
  return t;
}

/// The lowest point of a vertical flat or bull end (radius R, corner r, CL height cz) above a point at horizontal
/// distance e from its axis, from the definition: the flat bottom r below the CL point, then the corner's quarter
/// circle about the point R - r out and level with the CL point; +inf beyond R.
double end_bottom(double cz, double R, double r, double e) {
  if (e >= R) return std::numeric_limits<double>::infinity();
  if (e <= R - r) return cz - r;
  return cz - std::sqrt(r * r - (e - (R - r)) * (e - (R - r)));
}

/// CL points of `tool` on the cam at radius rho from phi0 to phi1, dropped on the design and lowered by depth_mm.
std::vector<ToolPosition> dropped_ring(const surface::PartFaces& cam, const toolpath::Tool& tool, double rho,
                                       double phi0, double phi1, double step, double depth_mm) {
  std::vector<ToolPosition> out;
  const int n = std::max(1, static_cast<int>(std::ceil((phi1 - phi0) * rho / step)));
  for (int k = 0; k <= n; ++k) {
    const double phi = phi0 + (phi1 - phi0) * k / n;
    const auto c = toolpath::drop_cutter(cam, rho * std::cos(phi), rho * std::sin(phi), tool);
    EXPECT_TRUE(c.has_value());
    out.push_back({c->center_mm - Eigen::Vector3d(0.0, 0.0, depth_mm), Eigen::Vector3d::UnitZ()});
  }
  return out;
}

TEST(Simulation, FlatAndBullEndsCutTheirBottomAndCornerAndNothingElse) {
  for (const toolpath::Tool& tool : {end_mill(toolpath::ToolShape::Flat, 1.0), end_mill(toolpath::ToolShape::Bull, 1.0, 0.3)}) {
    CamWindow w;
    HeightField& stock = w.stock;
    const HeightField& before = w.before;
    // Two positions plunged 30 um below their drop, off the cell centres.
    std::vector<ToolPosition> p = dropped_ring(w.cam, tool, 35.0031, 0.55, 0.55, 1.0, 0.03);
    const std::vector<ToolPosition> q = dropped_ring(w.cam, tool, 34.2, 0.62, 0.62, 1.0, 0.03);
    p.insert(p.end(), q.begin(), q.end());
    cut(stock, tool, p, w.o);
    std::size_t changed = 0, on_corner = 0;
    for (int iy = 0; iy < stock.ny; ++iy) {
      for (int ix = 0; ix < stock.nx; ++ix) {
        const std::size_t i = static_cast<std::size_t>(iy) * stock.nx + ix;
        if (std::isnan(before.z_mm[i])) {
          ASSERT_TRUE(std::isnan(stock.z_mm[i]));
          continue;
        }
        double expected = before.z_mm[i];
        for (const ToolPosition& t : p) {
          const double e = std::hypot(stock.x_of(ix) - t.center_mm.x(), stock.y_of(iy) - t.center_mm.y());
          const double z = end_bottom(t.center_mm.z(), tool.radius_mm, toolpath::corner_radius_of(tool), e);
          if (z < expected) {
            expected = z;
            on_corner += e > tool.radius_mm - toolpath::corner_radius_of(tool) ? 1 : 0;
          }
        }
        ASSERT_NEAR(stock.z_mm[i], expected, 1e-12) << toolpath::shape_name(tool.shape) << " " << ix << " " << iy;
        if (stock.z_mm[i] != before.z_mm[i]) ++changed;
      }
    }
    EXPECT_GT(changed, 2000u) << toolpath::shape_name(tool.shape);
    if (tool.shape == toolpath::ToolShape::Bull) {
      EXPECT_GT(on_corner, 500u);  // the corner cuts: the test sees it
    }
  }
}

TEST(Simulation, AFlatOrBullEndFiveMicronsBelowItsDropIsAGougeAndAtItsDropNone) {
  for (const toolpath::Tool& tool : {end_mill(toolpath::ToolShape::Flat, 1.0), end_mill(toolpath::ToolShape::Bull, 1.0, 0.3)}) {
    CamWindow w;
    std::vector<ToolPosition> p = dropped_ring(w.cam, tool, 35.0, 0.5, 0.6, 0.01, 0.0);
    HeightField nominal = w.stock;
    cut(nominal, tool, p, w.o);
    EXPECT_LT(deviation(nominal, w.cam, w.o).max_gouge_mm, 1e-9) << toolpath::shape_name(tool.shape);
    const std::vector<ToolPosition> deep = dropped_ring(w.cam, tool, 35.0, 0.54, 0.56, 0.01, 0.005);
    p.insert(p.end(), deep.begin(), deep.end());
    cut(w.stock, tool, p, w.o);
    const DeviationReport r = deviation(w.stock, w.cam, w.o);
    // 5 um along the axis below a flank whose normal is 4.5 deg off it; the deepest cell is within a cell's rise.
    const double n_z = 35.0 / std::hypot(35.0, w.cam.flanks[0].surface.pitch_mm_per_rad);
    EXPECT_NEAR(r.max_gouge_mm, 0.005 * n_z, 0.001) << toolpath::shape_name(tool.shape);
    const double phi = std::atan2(r.worst_gouge_xy.y(), r.worst_gouge_xy.x());
    EXPECT_GT(phi, 0.5) << toolpath::shape_name(tool.shape);
    EXPECT_LT(phi, 0.6) << toolpath::shape_name(tool.shape);
  }
}

TEST(Simulation, ATiltedFlatOrBullEndIsRefused) {
  CamWindow w;
  const toolpath::Tool flat = end_mill(toolpath::ToolShape::Flat, 1.0);
  std::vector<ToolPosition> p = dropped_ring(w.cam, flat, 35.0, 0.5, 0.5, 1.0, 0.0);
  p.push_back(p.back());
  p.back().axis = Eigen::Vector3d(0.0, 0.2, 1.0);
  EXPECT_THROW(cut(w.stock, flat, p, w.o), core::InvalidInput);
  EXPECT_NO_THROW(cut(w.stock, ball(1.0), p, w.o));  // a ball may tilt
}

TEST(Simulation, TheStockIsTheDesignRaisedByTheAllowanceAndNothingOutsideTheFace) {
  const surface::PartFaces gear = surface::end_face_gear_faces(test::d2());
  SimulationOptions o;
  o.cell_mm = 0.25;
  const HeightField f = make_stock(gear, o);
  std::size_t inside = 0;
  for (int iy = 0; iy < f.ny; ++iy) {
    for (int ix = 0; ix < f.nx; ++ix) {
      const Eigen::Vector2d c = f.center_of(ix, iy);
      const double z = f.z_mm[static_cast<std::size_t>(iy) * f.nx + ix];
      const std::optional<CellDesign> d = design_at(gear, c);
      ASSERT_EQ(d.has_value(), !std::isnan(z)) << ix << " " << iy;
      if (!d) continue;
      ++inside;
      ASSERT_EQ(z, d->z_mm + o.stock_allowance_mm);
      // The flank it names holds the design point, and its normal there has the z component given.
      const surface::HelicoidFlank& flank = gear.flanks[static_cast<std::size_t>(d->flank)].surface;
      const Eigen::Vector3d p(c.x(), c.y(), d->z_mm);
      ASSERT_LT(flank.closest_point(p).distance_mm, 1e-9) << ix << " " << iy;
      const double r = c.norm();
      double phi = std::atan2(c.y(), c.x());
      phi += core::two_pi * std::round((0.5 * (flank.domain.phi_min_rad + flank.domain.phi_max_rad) - phi) / core::two_pi);
      ASSERT_NEAR(d->normal_z, std::abs(flank.normal(r, phi).z()), 1e-12);
    }
  }
  // The annulus R_f..R_a of the cells: its area to a few cells' worth.
  const double area = std::numbers::pi * (gear.r_outer_mm * gear.r_outer_mm - gear.r_inner_mm * gear.r_inner_mm);
  EXPECT_NEAR(static_cast<double>(inside) * o.cell_mm * o.cell_mm, area, 0.01 * area);
  EXPECT_FALSE(design_at(gear, {0.0, 0.0}).has_value());
  EXPECT_FALSE(design_at(gear, {gear.r_outer_mm + 0.01, 0.0}).has_value());
}

TEST(Simulation, TheDeviationFiguresDoNotDependOnTheThreadCount) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  const surface::HelicoidFlank& f = cam.flanks[0].surface;
  SimulationOptions o = coarse();
  HeightField stock = make_stock(cam, o);
  std::vector<ToolPosition> p = helix(f, 35.0, 1.0, 0.0, 0.45, 0.65, 0.01);
  const std::vector<ToolPosition> deep = helix(f, 34.5, 1.0, 0.003, 0.5, 0.6, 0.01);
  p.insert(p.end(), deep.begin(), deep.end());
  cut(stock, ball(1.0), p, o);
  const std::vector<CellRegion> band = band_of(stock, cam, 0, 34.0, 36.0, 0.45, 0.65);
  core::Execution one;
  one.threads = 1;
  core::Execution two;
  two.threads = 2;
  const DeviationReport a = deviation(stock, cam, o, band, one);
  const DeviationReport b = deviation(stock, cam, o, band, two);
  EXPECT_GT(a.max_gouge_mm, 0.002);
  EXPECT_GT(a.band_cells, 1000u);
  EXPECT_EQ(a.max_gouge_mm, b.max_gouge_mm);
  EXPECT_EQ(a.worst_gouge_xy, b.worst_gouge_xy);
  EXPECT_EQ(a.max_scallop_mm, b.max_scallop_mm);
  EXPECT_EQ(a.mean_scallop_mm, b.mean_scallop_mm);
  EXPECT_EQ(a.max_outside_band_mm, b.max_outside_band_mm);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.uncut_band_cells, b.uncut_band_cells);
  ASSERT_EQ(a.deviation_mm.size(), b.deviation_mm.size());
  for (std::size_t i = 0; i < a.deviation_mm.size(); ++i) {
    if (std::isnan(a.deviation_mm[i])) {
      ASSERT_TRUE(std::isnan(b.deviation_mm[i])) << i;
    } else {
      ASSERT_EQ(a.deviation_mm[i], b.deviation_mm[i]) << i;
    }
  }
}

TEST(Simulation, PlannedCamFinishingStaysInTheBudget) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  toolpath::PlanOptions plan;
  plan.r_min_mm = 34.0;
  plan.r_max_mm = 36.0;
  const toolpath::Tool tool = ball(3.0);
  const toolpath::PlanResult planned = toolpath::plan_finishing(cam, tool, plan);
  ASSERT_TRUE(planned.ok);
  SimulationOptions o;
  o.cell_mm = 0.02;
  o.region = Region{-36.0, 36.0, 0.0, 36.0};
  HeightField stock = make_stock(cam, o);
  cut(stock, tool, positions_along(planned.path, motion_step_mm(3.0, 1e-4)), o);
  // Compare inside the passes' band on the working flank, clear of the crest and root.
  const double phi0 = cam.flanks[0].surface.domain.phi_min_rad + 0.2;
  const double phi1 = cam.flanks[0].surface.domain.phi_max_rad - 0.2;
  const DeviationReport d = deviation(stock, cam, o, band_of(stock, cam, 0, 34.1, 35.9, phi0, phi1));
  EXPECT_LE(d.max_gouge_mm, 0.5e-3);
  // Scallop target 2 um, plus the sampling (0.1 um) and the grid (cell^2 / 8R = 0.02 um).
  EXPECT_LE(d.max_scallop_mm, 2e-3 + 0.15e-3);
  EXPECT_GT(d.max_scallop_mm, 1e-3);
  EXPECT_EQ(d.uncut_band_cells, 0u);
}

/// The whole face of a part on a coarse grid, cut by a finishing plan over a narrow radial band and by one
/// position that no rotation repeats (a plunge 50 um into the first flank), with and without the symmetry.
struct SymmetryCase {
  const char* name;
  surface::PartKind part;
  int order;  // the rotation order the face's periods allow: 2 for U = 2 waves, 4 for z_E = 40 teeth
};

class SymmetricCut : public ::testing::TestWithParam<SymmetryCase> {};

TEST_P(SymmetricCut, EqualsTheFullComputationAndStatesTheOrderItUsed) {
  const surface::PartFaces part = surface::part_faces(test::d2(), GetParam().part);
  toolpath::PlanOptions plan;
  plan.r_min_mm = 37.0;
  plan.r_max_mm = 37.6;
  plan.scallop_mm = 0.01;
  const toolpath::Tool tool = ball(1.0);
  const toolpath::PlanResult planned = toolpath::plan_finishing(part, tool, plan);
  ASSERT_TRUE(planned.ok);
  std::vector<ToolPosition> p = positions_along(planned.path, motion_step_mm(1.0, 1e-3));
  const surface::HelicoidFlank& flank = part.flanks[0].surface;
  const double phi = 0.5 * (flank.domain.phi_min_rad + flank.domain.phi_max_rad);
  p.push_back({flank.point(37.3, phi) + (1.0 - 0.05) * flank.normal(37.3, phi), Eigen::Vector3d::UnitZ()});
  SimulationOptions o;
  o.cell_mm = 0.1;
  SimulationOptions full = o;
  full.use_symmetry = false;
  HeightField a = make_stock(part, o);
  HeightField b = make_stock(part, full);
  const CutStats used = cut(a, tool, p, o);
  const CutStats reference = cut(b, tool, p, full);
  EXPECT_EQ(used.symmetry_order, GetParam().order);
  EXPECT_EQ(used.periodic_positions + used.other_positions, p.size());
  EXPECT_GT(used.periodic_positions, p.size() * 9 / 10);  // the passes around the face repeat
  EXPECT_GE(used.other_positions, 1u);                    // the plunge does not
  EXPECT_EQ(reference.symmetry_order, 1);
  EXPECT_EQ(reference.other_positions, p.size());
  ASSERT_EQ(a.z_mm.size(), b.z_mm.size());
  std::size_t cut_cells = 0;
  for (std::size_t i = 0; i < a.z_mm.size(); ++i) {
    if (std::isnan(b.z_mm[i])) {
      ASSERT_TRUE(std::isnan(a.z_mm[i])) << i;
      continue;
    }
    ASSERT_NEAR(a.z_mm[i], b.z_mm[i], 1e-9) << i;
    const std::optional<CellDesign> design = design_at(part, b.center_of(static_cast<int>(i % b.nx), static_cast<int>(i / b.nx)));
    ASSERT_TRUE(design.has_value()) << i;
    if (b.z_mm[i] < design->z_mm + o.stock_allowance_mm - 1e-6) ++cut_cells;
  }
  EXPECT_GT(cut_cells, 1000u);
  // The plunge's gouge is where it was made and nowhere else: the deepest cell of both fields is the same one.
  const DeviationReport da = deviation(a, part, o);
  const DeviationReport db = deviation(b, part, full);
  EXPECT_NEAR(da.max_gouge_mm, db.max_gouge_mm, 1e-9);
  EXPECT_GT(db.max_gouge_mm, 0.01);
  EXPECT_EQ(da.worst_gouge_xy, db.worst_gouge_xy);

  // A stock that does not repeat (a model earlier operations cut unevenly: every 97th cell 0.1 mm lower, every 89th
  // 0.2 mm higher) is cut with the symmetry all the same, and the result is still the full computation's.
  HeightField c = make_stock(part, o);
  for (std::size_t i = 0; i < c.z_mm.size(); ++i) {
    if (i % 97 == 0) c.z_mm[i] -= 0.1;
    if (i % 89 == 0) c.z_mm[i] += 0.2;
  }
  HeightField d = c;
  const CutStats uneven = cut(c, tool, p, o);
  cut(d, tool, p, full);
  EXPECT_EQ(uneven.symmetry_order, GetParam().order);
  EXPECT_GT(uneven.periodic_positions, p.size() * 9 / 10);
  for (std::size_t i = 0; i < c.z_mm.size(); ++i) {
    if (std::isnan(d.z_mm[i])) {
      ASSERT_TRUE(std::isnan(c.z_mm[i])) << i;
      continue;
    }
    ASSERT_NEAR(c.z_mm[i], d.z_mm[i], 1e-9) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Simulation, SymmetricCut,
                         ::testing::Values(SymmetryCase{"cam", surface::PartKind::WaveGenerator, 2},
                                           SymmetryCase{"gear", surface::PartKind::EndFaceGear, 4}),
                         [](const ::testing::TestParamInfo<SymmetryCase>& c) { return std::string(c.param.name); });

TEST(Simulation, AGridOverARegionOrPositionsThatDoNotRepeatAreCutInFull) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  const auto p = helix(cam.flanks[0].surface, 35.0, 1.0, 0.0, 0.5, 0.7, 0.01);
  HeightField region = make_stock(cam, coarse());
  EXPECT_EQ(cut(region, ball(1.0), p, coarse()).symmetry_order, 1);
  SimulationOptions o;
  o.cell_mm = 0.1;
  HeightField whole = make_stock(cam, o);
  // A helix over a part of one flank, which no rotation maps onto itself, on a stock that does not repeat (one cell
  // lower than its rotations): every position cuts every cell.
  const std::size_t lowered = static_cast<std::size_t>(whole.axis_cell + 360) * whole.nx + whole.axis_cell + 10;
  ASSERT_FALSE(std::isnan(whole.z_mm[lowered]));
  whole.z_mm[lowered] -= 0.01;
  const CutStats stats = cut(whole, ball(1.0), p, o);
  EXPECT_EQ(stats.symmetry_order, 1);
  EXPECT_EQ(stats.other_positions, p.size());
}

TEST(Simulation, BadOptionsNameTheKey) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  SimulationOptions o;
  o.cell_mm = 0.0;
  try {
    (void)make_stock(cam, o);
    FAIL();
  } catch (const core::InvalidInput& e) {
    EXPECT_EQ(e.diagnostics().at(0).key, "cell_mm");
  }
}

}  // namespace
}  // namespace helicam::verify

namespace helicam::verify {
namespace {

TEST(Simulation, AStopRequestEndsTheCutWithCancelled) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  const SimulationOptions o = coarse();
  HeightField stock = make_stock(cam, o);
  // More positions than one poll interval, so the cut polls the flag.
  const auto p = helix(cam.flanks[0].surface, 35.0, 1.0, 0.0, 0.5, 0.7, 1e-5);
  ASSERT_GT(p.size(), 10000u);
  std::atomic<bool> stop{true};
  core::Execution execution;
  execution.stop = &stop;
  EXPECT_THROW(cut(stock, ball(1.0), p, o, execution), core::Cancelled);
  EXPECT_THROW((void)make_stock(cam, o, execution), core::Cancelled);
}

TEST(Simulation, AGridOfMoreCellsThanTheBoundIsRefusedBeforeItIsMade) {
  const surface::PartFaces cam = surface::wave_generator_faces(test::d2());
  SimulationOptions o;
  o.cell_mm = 0.005;  // (90 / 0.005)^2 = 3.2e8 cells
  EXPECT_THROW((void)make_stock(cam, o), core::InvalidInput);
}

}  // namespace
}  // namespace helicam::verify
