#pragma once
/// \file The setup sheet: one self-contained HTML page (DIR/report.html) for the shop floor, made from a run's
/// report (report.json) and a scene to draw. The page holds the job and design summary, per setup its stock
/// and fixture frame, the tools, one row per operation with its figures, findings and checks, the times per
/// part and per setup, and an interactive 3D view (three.js from Debian's libjs-three and its OrbitControls,
/// inlined at build time: the page needs no network). What the view draws is decimated here, so that a big
/// job's page stays a few MB. Setup frames in mm; angles in the report as report.json writes them.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "helicam/mesh/tri_mesh.hpp"
#include "helicam/toolpath/tool.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::report_html {

/// How finely the view draws (what the page weighs).
struct SceneOptions {
  double path_tolerance_mm = 0.01;       ///< drawn toolpath polyline within this of the path [mm], > 0
  std::size_t max_path_points = 300000;  ///< most drawn points of one toolpath (coarser tolerance beyond) [-], >= 2
  std::size_t max_deviation_points = 200000;  ///< most cells of one deviation map drawn (every k-th row/column) [-], >= 1
};

/// One setup (one part as it is clamped): the part mesh and its stock, in the setup frame [mm].
struct SetupScene {
  std::string name;  ///< the setup, as report.json names an operation's part ("wave_generator", "tooth_front_end")
  mesh::TriMesh part;
  mesh::TriMesh stock_mesh;  ///< the stock as drawn: its annulus (bounding annulus of an offset stock) over the part's extent
};

/// A toolpath as drawn: the polyline of its ball centres (screws sampled, then decimated), per point the kind
/// of the move arriving there and the tool's tilt from the part axis.
struct DrawnPath {
  std::vector<float> points_mm;     ///< x y z per point, setup frame [mm]
  std::vector<std::uint8_t> kinds;  ///< toolpath::FeedKind of each point (0 rapid, 1 feed, 2 link, 3 plunge, 4 retract)
  std::vector<std::uint8_t> tilt_deg;  ///< angle of the tool axis from +z at each point [deg], rounded, 0..180
};

/// The deviation map of a simulated cut, as drawn: cell centres on the simulated surface with their deviation.
struct DrawnDeviation {
  std::vector<float> points_mm;        ///< x y z per drawn cell [mm]
  std::vector<float> deviation_mm;     ///< simulated minus design height per drawn cell [mm] (< 0: gouge)
  double cell_mm = 0.0;                ///< drawn cell spacing [mm]
  double gouge_limit_mm = 0.0;         ///< the operation's gouge tolerance [mm]
  double scallop_limit_mm = 0.0;       ///< scallop target plus the simulation error [mm]
};

/// One operation as drawn.
struct OperationScene {
  std::string name;   ///< the operation (report.json's name)
  std::string setup;  ///< its SetupScene::name
  DrawnPath path;
  std::vector<double> tool_profile_mm;  ///< r z pairs of the tool's outline from the tip up [mm]
  Eigen::Vector3f tool_tip_mm = Eigen::Vector3f::Zero();  ///< where the tool is shown: its tip [mm]
  Eigen::Vector3f tool_axis = Eigen::Vector3f::UnitZ();   ///< unit tool axis there, tip toward holder
  std::optional<DrawnDeviation> deviation;              ///< after a simulation
};

struct Scene {
  std::vector<SetupScene> setups;
  std::vector<OperationScene> operations;
};

/// The drawn polyline of a toolpath: screws sampled and the result simplified to options.path_tolerance_mm
/// (tolerance doubled until at most options.max_path_points remain); every change of move kind is kept.
DrawnPath drawn_path(const toolpath::Toolpath& path, const SceneOptions& options = {});

/// The tool's outline as r z pairs from the tip (0, 0) over the end (a ball; a flat bottom and its torus corner),
/// flutes, neck, shank and holder [mm].
std::vector<double> tool_profile_mm(const toolpath::Tool& tool);

/// A height grid as drawn: cells with a finite deviation, every k-th row and column so that at most
/// options.max_deviation_points remain. `deviation_mm` and `z_mm` have nx * ny values, row by row from the centre (x0, y0) of cell (0, 0).
DrawnDeviation drawn_deviation(int nx, int ny, double x0_mm, double y0_mm, double cell_mm,
                               const std::vector<float>& deviation_mm, const std::vector<double>& z_mm,
                               double gouge_limit_mm, double scallop_limit_mm, const SceneOptions& options = {});

/// The page for one run. `report` is what report.json holds, with the keys "setups" and "tools" and, per
/// operation, its "settings" (job/setup_sheet.hpp adds them). Throws core::InvalidInput when an operation of
/// the scene names a setup the scene lacks.
std::string setup_sheet_html(const nlohmann::json& report, const Scene& scene);

/// The index page of a batch: one row per job of `summary` (what summary.json holds) with its status, swept
/// values and figures, linking to <id>/report.html.
std::string batch_index_html(const nlohmann::json& summary);

}  // namespace helicam::report_html
