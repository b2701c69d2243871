#include "helicam/job/setup_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "helicam/cad/part_solid.hpp"
#include "helicam/core/units.hpp"
#include "helicam/job/tool_table.hpp"
#include "helicam/mesh/tessellate.hpp"

namespace helicam::job {

using nlohmann::json;

namespace {

/// Chord tolerance of the drawn part meshes [mm]: fine enough to see the flanks, a few MB for D2.
constexpr double kDrawnMeshTolerance_mm = 0.01;
/// Angular intervals of a drawn stock ring over a full turn.
constexpr int kStockSegments = 96;

std::string rotary_chain(const post::Machine& m) {
  std::string chain;
  for (const post::RotaryAxis& r : m.rotary) {
    chain += fmt::format("{}{} about ({}, {}, {})", chain.empty() ? "" : ", ", r.letter, r.direction.x(),
                         r.direction.y(), r.direction.z());
  }
  return chain;
}

}  // namespace

mesh::TriMesh stock_mesh(const surface::Stock& b, const surface::PartFaces& part) {
  const double phi0 = part.phi_begin_rad;
  const double phi1 = part.full_turn ? part.phi_begin_rad + 2.0 * M_PI : part.phi_end_rad;
  const int n = std::max(4, static_cast<int>(std::ceil(kStockSegments * (phi1 - phi0) / (2.0 * M_PI))));
  mesh::TriMesh m;
  for (int i = 0; i <= n; ++i) {
    const double phi = phi0 + (phi1 - phi0) * i / n;
    const double c = std::cos(phi), sn = std::sin(phi);
    for (const double r : {b.r_inner_mm, b.r_outer_mm}) {
      for (const double z : {b.z_min_mm, b.z_max_mm}) m.vertices.emplace_back(r * c, r * sn, z);
    }
  }
  // Per station: 0 inner bottom, 1 inner top, 2 outer bottom, 3 outer top; four quads between stations.
  const std::array<std::array<int, 2>, 4> sides = {{{0, 2}, {2, 3}, {3, 1}, {1, 0}}};
  for (int i = 0; i < n; ++i) {
    const int a = 4 * i, c = 4 * (i + 1);
    for (const auto& [p, q] : sides) {
      m.triangles.push_back({a + p, c + p, c + q});
      m.triangles.push_back({a + p, c + q, a + q});
    }
  }
  return m;
}

SetupStock setup_stock(const Job& job, surface::PartKind setup, double allowance_above_mm) {
  const surface::PartFaces part = part_faces(job, setup);
  SetupStock s;
  const surface::Stock* given = job.stock_of(setup);
  s.given = given != nullptr;
  s.stock = given ? *given : surface::derived_stock(part, allowance_above_mm);
  s.bounds = surface::bounding_annulus(s.stock, part);
  s.volume_mm3 = surface::volume_mm3(s.stock, part);
  return s;
}

std::string physical_part_name(surface::PartKind setup) {
  const bool tooth_end = setup == surface::PartKind::ToothFrontEnd || setup == surface::PartKind::ToothRearEnd;
  return surface::part_name(tooth_end ? surface::PartKind::OscillatingTooth : setup);
}

json tools_json(const Job& job) {
  json tools = json::array();
  for (const NamedTool& t : job.tools) {
    std::set<int> numbers;
    for (const Operation& op : job.operations) {
      if (op.tool == t.name) numbers.insert(op.tool_number);
    }
    const toolpath::Tool& k = t.tool;
    tools.push_back({{"name", t.name},
                     {"numbers", numbers},
                     {"shape", toolpath::shape_name(k.shape)},
                     {"description", tool_shape(k)},
                     {"radius_mm", k.radius_mm},
                     {"corner_radius_mm", toolpath::corner_radius_of(k)},
                     {"taper_deg", core::rad_to_deg(k.taper_angle_rad)},
                     {"flute_length_mm", k.flute_length_mm},
                     {"neck_radius_mm", k.neck_radius_mm},
                     {"neck_length_mm", k.neck_length_mm},
                     {"shank_radius_mm", k.shank_radius_mm},
                     {"shank_length_mm", k.shank_length_mm},
                     {"stick_out_mm", stick_out_mm(k)},
                     {"overall_length_mm", toolpath::overall_length_mm(k)}});
  }
  return tools;
}

json operation_settings_json(const Operation& op) {
  static const char* const kAxes[] = {"fixed", "lead_tilt", "bisector", "auto"};
  return {{"tool", op.tool},
          {"tool_number", op.tool_number},
          {"feed_mm_per_min", op.feed_mm_per_min},
          {"rapid_mm_per_min", op.rapid_mm_per_min},
          {"spindle_rpm", op.spindle_rpm},
          {"kind", operation_kind_name(op.kind)},
          // A roughing has no scallop target (null: shown "-"); its chord tolerance is its rings'.
          {"scallop_mm", op.kind == OperationKind::Rough ? json() : json(op.plan.scallop_mm)},
          {"chord_tolerance_mm", op.kind == OperationKind::Rough ? op.rough.chord_tolerance_mm : op.plan.chord_tolerance_mm},
          {"stock_to_leave_mm", op.check.stock_to_leave_mm},
          {"gouge_tolerance_mm", op.check.gouge_tolerance_mm},
          {"post_tolerance_mm", op.post_tolerance_mm},
          {"axis", kAxes[static_cast<int>(op.axis)]},
          {"machine", op.machine.name},
          {"program_extension", op.machine.dialect.extension}};
}

std::string stock_description(const SetupStock& s) {
  const surface::Stock& k = s.bounds;
  const std::string ring = fmt::format("ring r {:.6g} .. {:.6g} mm, z {:.6g} .. {:.6g} mm", k.r_inner_mm, k.r_outer_mm,
                                       k.z_min_mm, k.z_max_mm);
  if (s.stock.kind == surface::StockKind::Annulus) return ring;
  return fmt::format("design offset by {:.6g} mm, within {}", s.stock.allowance_mm, ring);
}

json stock_json(const SetupStock& s) {
  const surface::Stock& k = s.bounds;
  json j = {{"kind", s.stock.kind == surface::StockKind::Annulus ? "annulus" : "offset"},
            {"given", s.given},
            {"r_inner_mm", k.r_inner_mm},
            {"r_outer_mm", k.r_outer_mm},
            {"z_min_mm", k.z_min_mm},
            {"z_max_mm", k.z_max_mm},
            {"volume_mm3", s.volume_mm3}};
  if (s.stock.kind == surface::StockKind::Offset) j["allowance_mm"] = s.stock.allowance_mm;
  return j;
}

std::string setup_description(const Operation& op) {
  const Eigen::Vector3d& w = op.machine.work_offset_mm;
  return fmt::format("{}, machined face up, part axis along the machine Z at zero rotaries, work offset {} at x {:.6g} "
                     "y {:.6g} z {:.6g}",
                     surface::part_name(op.part), op.machine.work_offset_code, w.x(), w.y(), w.z());
}

namespace {

std::size_t setup_index(const std::vector<surface::PartKind>& kinds, surface::PartKind setup) {
  const auto it = std::find(kinds.begin(), kinds.end(), setup);
  if (it == kinds.end()) throw std::logic_error("SheetBuilder: the stock of a setup without an operation");
  return static_cast<std::size_t>(it - kinds.begin());
}

}  // namespace

const SetupStock& SheetBuilder::stock(surface::PartKind setup) const { return stocks_[setup_index(kinds_, setup)]; }

const mesh::TriMesh* SheetBuilder::stock_mesh(surface::PartKind setup) const {
  const auto it = std::find(kinds_.begin(), kinds_.end(), setup);
  return it == kinds_.end() ? nullptr : &scene_.setups[static_cast<std::size_t>(it - kinds_.begin())].stock_mesh;
}

SheetBuilder::SheetBuilder(const Job& job, report_html::SceneOptions options) : job_(job), options_(options) {}

void SheetBuilder::add_operation(const Operation& op, const toolpath::Toolpath& path) {
  const std::string setup = surface::part_name(op.part);
  if (std::find(kinds_.begin(), kinds_.end(), op.part) == kinds_.end()) {
    const surface::PartFaces part = part_faces(job_, op.part);
    mesh::TessellationOptions drawn;
    drawn.chord_tolerance_mm = kDrawnMeshTolerance_mm;
    drawn.measure_deviation = false;
    report_html::SetupScene s;
    s.name = setup;
    s.part = mesh::tessellate(part, drawn).mesh;
    stocks_.push_back(setup_stock(job_, op.part, op.simulation.stock_allowance_mm));
    s.stock_mesh = job::stock_mesh(stocks_.back().bounds, part);
    scene_.setups.push_back(std::move(s));
    kinds_.push_back(op.part);
  }
  report_html::OperationScene o;
  o.name = op.name;
  o.setup = setup;
  o.path = report_html::drawn_path(path, options_);
  const toolpath::Tool& tool = job_.tool_of(op);
  o.tool_profile_mm = report_html::tool_profile_mm(tool);
  if (!path.poses.empty()) {
    const toolpath::Pose& p = path.poses[path.passes.empty() ? 0 : path.passes.front().first_pose];
    o.tool_axis = p.axis.normalized().cast<float>();
    o.tool_tip_mm = (p.center_mm - toolpath::corner_radius_of(tool) * p.axis.normalized()).cast<float>();
  }
  scene_.operations.push_back(std::move(o));
}

void SheetBuilder::add_deviation(const std::string& operation, const report_html::DrawnDeviation& deviation) {
  for (report_html::OperationScene& o : scene_.operations) {
    if (o.name == operation) o.deviation = deviation;
  }
}

json SheetBuilder::setups_json() const {
  json setups = json::array();
  for (std::size_t i = 0; i < scene_.setups.size(); ++i) {
    const report_html::SetupScene& s = scene_.setups[i];
    json fixtures = json::array();
    std::set<std::string> machines;
    double allowance = 0.0;
    for (const Operation& op : job_.operations) {
      if (op.part != kinds_[i]) continue;
      allowance = op.simulation.stock_allowance_mm;
      if (!machines.insert(op.machine.name).second) continue;
      json rotary = json::array();
      for (const post::RotaryAxis& r : op.machine.rotary) {
        rotary.push_back(fmt::format("{} = 0 at part angle 0 (+x of the part frame), about ({}, {}, {})", r.letter,
                                     r.direction.x(), r.direction.y(), r.direction.z()));
      }
      const Eigen::Vector3d& w = op.machine.work_offset_mm;
      fixtures.push_back({{"machine", op.machine.name},
                          {"work_offset_code", op.machine.work_offset_code},
                          {"work_offset_mm", {w.x(), w.y(), w.z()}},
                          {"rotary_chain", rotary_chain(op.machine)},
                          {"rotary", rotary}});
    }
    setups.push_back({{"name", s.name},
                      {"part", physical_part_name(kinds_[i])},
                      {"face", "machined face up: part axis = machine +Z at zero rotaries, part origin = work offset"},
                      {"stock", stock_json(stocks_[i])},
                      {"allowance_mm", allowance},
                      {"fixtures", fixtures}});
  }
  return setups;
}

std::string SheetBuilder::html(const json& report) const { return report_html::setup_sheet_html(report, scene_); }

}  // namespace helicam::job
