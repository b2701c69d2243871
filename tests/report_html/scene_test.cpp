// What the setup sheet draws: the toolpath polyline stays within its tolerance of the exact path and keeps every
// change of move kind, the point budget holds, the deviation map is thinned evenly, the tool outline follows the
// tool, and the page carries every operation's row and the scene.

#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "helicam/report_html/setup_sheet.hpp"

namespace {

using namespace helicam;

/// A helix pass of `turns` turns at radius rho as screws of a quarter turn each, then a retract and a rapid.
toolpath::Toolpath helix_path(double rho, double turns, double pitch) {
  toolpath::Toolpath path;
  path.ball_radius_mm = 1.0;
  toolpath::Pose p;
  p.center_mm = {rho, 0.0, 0.0};
  p.feed = toolpath::FeedKind::Plunge;
  path.poses.push_back(p);
  const int quarters = static_cast<int>(std::round(4 * turns));
  for (int i = 0; i < quarters; ++i) {
    const toolpath::ScrewMove screw{M_PI / 2, pitch};
    toolpath::Pose next = toolpath::screw_pose(path.poses.back(), screw, M_PI / 2);
    next.feed = toolpath::FeedKind::Feed;
    path.moves.emplace_back(screw);
    path.poses.push_back(next);
  }
  toolpath::Pose up = path.poses.back();
  up.center_mm.z() += 5.0;
  up.feed = toolpath::FeedKind::Retract;
  path.moves.emplace_back(toolpath::LinearMove{});
  path.poses.push_back(up);
  toolpath::Pose away = up;
  away.center_mm = {0.0, 0.0, 20.0};
  away.axis = Eigen::Vector3d(0.0, std::sin(0.5), std::cos(0.5));
  away.feed = toolpath::FeedKind::Rapid;
  path.moves.emplace_back(toolpath::LinearMove{});
  path.poses.push_back(away);
  return path;
}

double distance_to_polyline(const Eigen::Vector3d& q, const std::vector<float>& pts) {
  double best = 1e9;
  for (std::size_t i = 0; i + 5 < pts.size(); i += 3) {
    const Eigen::Vector3d a(pts[i], pts[i + 1], pts[i + 2]);
    const Eigen::Vector3d b(pts[i + 3], pts[i + 4], pts[i + 5]);
    const double t = std::clamp((q - a).dot(b - a) / std::max(1e-30, (b - a).squaredNorm()), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - q).norm());
  }
  return best;
}

TEST(DrawnPath, StaysWithinItsToleranceOfTheExactHelixAndKeepsTheMoveKinds) {
  const toolpath::Toolpath path = helix_path(40.0, 2.0, 0.3);
  report_html::SceneOptions options;
  options.path_tolerance_mm = 0.01;
  const report_html::DrawnPath drawn = report_html::drawn_path(path, options);
  ASSERT_EQ(drawn.points_mm.size(), 3 * drawn.kinds.size());
  ASSERT_EQ(drawn.tilt_deg.size(), drawn.kinds.size());
  // Every point of the exact helix (sampled 50x finer than any drawn chord) lies within the display tolerance
  // of sampling plus simplification (each at most the tolerance).
  for (int i = 0; i <= 2000; ++i) {
    const double u = 4 * M_PI * i / 2000.0;
    const Eigen::Vector3d q(40.0 * std::cos(u), 40.0 * std::sin(u), 0.3 * u);
    EXPECT_LE(distance_to_polyline(q, drawn.points_mm), 2 * options.path_tolerance_mm + 1e-5) << u;
  }
  // Far fewer points than the screw sampling alone, and the kinds in path order: plunge, feed..., retract, rapid.
  EXPECT_LT(drawn.kinds.size(), 2000u);
  EXPECT_EQ(drawn.kinds.front(), static_cast<std::uint8_t>(toolpath::FeedKind::Plunge));
  EXPECT_EQ(drawn.kinds[drawn.kinds.size() - 2], static_cast<std::uint8_t>(toolpath::FeedKind::Retract));
  EXPECT_EQ(drawn.kinds.back(), static_cast<std::uint8_t>(toolpath::FeedKind::Rapid));
  EXPECT_EQ(drawn.tilt_deg.front(), 0);
  EXPECT_EQ(drawn.tilt_deg.back(), static_cast<std::uint8_t>(std::lround(0.5 * 180 / M_PI)));  // 29 deg
  // The end points are the path's own.
  EXPECT_FLOAT_EQ(drawn.points_mm[0], 40.0f);
  EXPECT_FLOAT_EQ(drawn.points_mm[drawn.points_mm.size() - 1], 20.0f);
}

TEST(DrawnPath, CoarsensToTheBudget) {
  const toolpath::Toolpath path = helix_path(40.0, 20.0, 0.05);
  report_html::SceneOptions options;
  options.path_tolerance_mm = 1e-4;
  const std::size_t fine = report_html::drawn_path(path, options).kinds.size();
  options.max_path_points = fine / 4;
  const std::size_t coarse = report_html::drawn_path(path, options).kinds.size();
  EXPECT_LE(coarse, options.max_path_points);
  EXPECT_GT(coarse, 4u);
}

TEST(DrawnDeviation, ThinsEveryKthCellToTheBudgetAndSkipsCellsOutsideThePart) {
  const int n = 100;
  std::vector<float> dev(n * n);
  std::vector<double> z(n * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      dev[j * n + i] = i < 10 ? NAN : 1e-3f * static_cast<float>(i);
      z[j * n + i] = 0.5 * j;
    }
  }
  report_html::SceneOptions options;
  options.max_deviation_points = 2500;  // 9000 finite cells: every 2nd row and column -> 45 x 50
  const report_html::DrawnDeviation d = report_html::drawn_deviation(n, n, -5.0, 1.0, 0.1, dev, z, 1e-3, 2e-3, options);
  EXPECT_EQ(d.deviation_mm.size(), 45u * 50u);
  EXPECT_EQ(d.points_mm.size(), 3 * d.deviation_mm.size());
  EXPECT_DOUBLE_EQ(d.cell_mm, 0.2);
  // The first drawn cell: column 10, row 0, at the cell centre x0 + 10 * cell.
  EXPECT_FLOAT_EQ(d.points_mm[0], static_cast<float>(-5.0 + 10 * 0.1));
  EXPECT_FLOAT_EQ(d.points_mm[1], 1.0f);
  EXPECT_FLOAT_EQ(d.deviation_mm[0], 1e-2f);
  EXPECT_THROW(report_html::drawn_deviation(n, n - 1, 0, 0, 0.1, dev, z, 1e-3, 2e-3), core::InvalidInput);
}

TEST(ToolProfile, RunsFromTheTipOverTheBallToTheHolderTop) {
  toolpath::Tool tool;
  tool.radius_mm = 2.0;
  const std::vector<double> rz = report_html::tool_profile_mm(tool);
  ASSERT_EQ(rz.size() % 2, 0u);
  EXPECT_EQ(rz[0], 0.0);
  EXPECT_EQ(rz[1], 0.0);
  double widest = 0.0;
  for (std::size_t i = 2; i < rz.size(); i += 2) {
    EXPECT_GE(rz[i + 1], rz[i - 1] - 1e-12) << "z goes up from the tip";
    if (rz[i + 1] <= tool.radius_mm + 1e-12) {
      const double zc = rz[i + 1] - tool.radius_mm;  // on the ball: r^2 + (z - R)^2 = R^2
      EXPECT_NEAR(rz[i] * rz[i] + zc * zc, tool.radius_mm * tool.radius_mm, 1e-9);
    }
    widest = std::max(widest, rz[i]);
  }
  EXPECT_NEAR(rz[rz.size() - 1], toolpath::overall_length_mm(tool), 1e-9);
  EXPECT_EQ(rz[rz.size() - 2], 0.0);
  EXPECT_EQ(widest, tool.holder.front().radius_bottom_mm);
}

TEST(ToolProfile, DrawsTheFlatBottomAndTheBullNoseCorner) {
  toolpath::Tool flat;
  flat.shape = toolpath::ToolShape::Flat;
  flat.radius_mm = 2.0;
  toolpath::Tool bull = flat;
  bull.shape = toolpath::ToolShape::Bull;
  bull.corner_radius_mm = 0.5;
  for (const toolpath::Tool& tool : {flat, bull}) {
    const double R = tool.radius_mm, r = toolpath::corner_radius_of(tool);
    const std::vector<double> rz = report_html::tool_profile_mm(tool);
    ASSERT_EQ(rz.size() % 2, 0u);
    // From the tip on the axis straight out along the flat bottom to R - r.
    EXPECT_EQ(rz[0], 0.0);
    EXPECT_EQ(rz[1], 0.0);
    EXPECT_EQ(rz[2], R - r);
    EXPECT_EQ(rz[3], 0.0);
    bool reached_r = false;
    for (std::size_t i = 2; i < rz.size(); i += 2) {
      EXPECT_GE(rz[i + 1], rz[i - 1] - 1e-12) << "z goes up from the tip";
      if (rz[i + 1] > 0.0 && rz[i + 1] <= r) {  // on the corner: (radius - (R - r))^2 + (z - r)^2 = r^2
        const double u = rz[i] - (R - r), w = rz[i + 1] - r;
        EXPECT_NEAR(u * u + w * w, r * r, 1e-9) << i;
      }
      if (rz[i] == R && rz[i + 1] <= r + 1e-12) reached_r = true;  // R where the corner ends (at the tip when flat)
    }
    EXPECT_TRUE(reached_r);
    EXPECT_NEAR(rz[rz.size() - 1], toolpath::overall_length_mm(tool), 1e-9);
  }
}

TEST(SetupSheet, HasEveryOperationRowAndRejectsAnOperationWithoutItsSetup) {
  const nlohmann::json report = nlohmann::json::parse(R"({
    "job": "j.toml", "helicam_version": "0", "ok": false,
    "design": {"U": 2, "lambda": 0.7, "ratios": {"carrier_fixed": 20.0}, "angles_deg": []},
    "setups": [{"name": "wave_generator", "part": "wave_generator", "face": "up", "allowance_mm": 0.05,
                "stock": {"r_inner_mm": 30, "r_outer_mm": 45, "z_min_mm": -10, "z_max_mm": 6.05},
                "fixtures": [{"machine": "m", "work_offset_code": "G54", "work_offset_mm": [0, 0, 0], "rotary": []}]}],
    "tools": [{"name": "b<3>", "numbers": [3], "shape": "ball", "description": "ball end mill R 3 mm",
               "radius_mm": 3, "corner_radius_mm": 3, "flute_length_mm": 6,
               "neck_radius_mm": 2.8, "neck_length_mm": 10, "shank_radius_mm": 3, "shank_length_mm": 30,
               "stick_out_mm": 46, "overall_length_mm": 66}],
    "operations": [{"name": "cam", "part": "wave_generator", "ok": false, "error": "gouges </script>",
                    "findings": ["band 80 %"], "passes": 7, "poses": 70, "cut_length_mm": 1234.5,
                    "machining_time_min": 1.04, "blocks": 80, "worst_gouge_mm": 0.001, "collision_events": 0,
                    "min_body_clearance_mm": 1.5, "verified": false, "machine": "m",
                    "files": [{"path": "cam.ngc", "bytes": 1}],
                    "settings": {"tool": "b<3>", "tool_number": 3, "feed_mm_per_min": 600, "spindle_rpm": 10000,
                                 "scallop_mm": 0.002, "chord_tolerance_mm": 0.001, "gouge_tolerance_mm": 0.0005,
                                 "post_tolerance_mm": 0.001, "machine": "m", "program_extension": "ngc"}}]})");
  report_html::Scene scene;
  report_html::SetupScene s;
  s.name = "wave_generator";
  s.part.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.part.triangles = {{0, 1, 2}};
  scene.setups.push_back(s);
  report_html::OperationScene o;
  o.name = "cam";
  o.setup = "wave_generator";
  o.path = report_html::drawn_path(helix_path(40.0, 1.0, 0.1));
  scene.operations.push_back(o);
  const std::string html = report_html::setup_sheet_html(report, scene);
  EXPECT_NE(html.find("<tr data-operation=\"cam\" data-ok=\"no\">"), std::string::npos);
  EXPECT_NE(html.find("<td data-key=\"passes\">7</td>"), std::string::npos);
  EXPECT_NE(html.find("<td data-key=\"machining_time_min\">1.0</td>"), std::string::npos);
  EXPECT_NE(html.find("<td data-key=\"cut_length_m\">1.23</td>"), std::string::npos);
  EXPECT_NE(html.find("<td data-key=\"program\"><a href=\"cam.ngc\">cam.ngc</a></td>"), std::string::npos);
  EXPECT_NE(html.find("<li class=\"error\">gouges &lt;/script&gt;</li>"), std::string::npos);
  EXPECT_NE(html.find("b&lt;3&gt;"), std::string::npos);
  EXPECT_NE(html.find("<td>ball end mill R 3 mm</td><td>3</td><td>3</td><td>6</td>"), std::string::npos);  // shape, R, r
  EXPECT_NE(html.find("id=\"helicam-scene\""), std::string::npos);
  EXPECT_NE(html.find("THREE"), std::string::npos);  // three.js inlined
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // nothing fetched
  scene.operations.front().setup = "end_face_gear";
  EXPECT_THROW(report_html::setup_sheet_html(report, scene), core::InvalidInput);
}

}  // namespace
