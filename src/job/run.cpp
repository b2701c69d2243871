#include "helicam/job/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "helicam/collision/check_toolpath.hpp"
#include "helicam/collision/gouge_checker.hpp"
#include "helicam/collision/response.hpp"
#include "helicam/core/atomic_file.hpp"
#include "helicam/core/unbounded.hpp"
#include "helicam/core/units.hpp"
#include "helicam/drive/design_summary.hpp"
#include "helicam/job/posting.hpp"
#include "helicam/job/report_json.hpp"
#include "helicam/job/setup_sheet.hpp"
#include "helicam/job/tool_table.hpp"
#include "helicam/job/toolpath_csv.hpp"
#include "helicam/mesh/tessellate.hpp"
#include "helicam/post/gcode.hpp"
#include "helicam/post/moves.hpp"
#include "helicam/post/program.hpp"
#include "helicam/preview/deviation_preview.hpp"
#include "helicam/preview/job_preview.hpp"
#include "helicam/verify/band.hpp"
#include "helicam/verify/positions.hpp"
#include "helicam/verify/program_cut.hpp"
#include "helicam/verify/simulation.hpp"
#include "staging.hpp"

namespace helicam::job {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Path lengths by what the machine does on them [mm].
void measure_lengths(const toolpath::Toolpath& path, OperationSummary& s) {
  for (std::size_t i = 0; i + 1 < path.poses.size(); ++i) {
    (path.poses[i + 1].feed == toolpath::FeedKind::Rapid ? s.rapid_length_mm : s.cut_length_mm) +=
        toolpath::move_length_mm(path, i);
  }
}

json event_json(const collision::GougeEvent& e) {
  return {{"kind", e.kind == collision::EventKind::Gouge ? "gouge" : "collision"},
          {"pose", e.pose},
          {"on_move", e.on_move},
          {"move_parameter", e.move_parameter},
          {"body", collision::body_name(e.body)},
          {"obstacle", e.obstacle},
          {"face", collision::face_name(e.face)},
          {"depth_mm", e.depth_mm},
          {"required_clearance_mm", e.required_clearance_mm},
          {"location_mm", {e.location_mm.x(), e.location_mm.y(), e.location_mm.z()}},
          {"tool_point_mm", {e.tool_point_mm.x(), e.tool_point_mm.y(), e.tool_point_mm.z()}},
          {"description", collision::describe(e)}};
}

/// Events listed in a gouge report file; the counts and the worst events cover them all.
constexpr std::size_t kListedEvents = 1000;

json report_json(const collision::GougeReport& r) {
  json events = json::array();
  for (std::size_t i = 0; i < std::min(r.events.size(), kListedEvents); ++i) events.push_back(event_json(r.events[i]));
  json clearances = json::array();
  for (const auto& c : r.part_clearance) {
    clearances.push_back({{"body", collision::body_name(c.body)},
                          {"measured", c.measured},
                          {"min_clearance_mm", std::isfinite(c.min_clearance_mm) ? json(c.min_clearance_mm) : json()},
                          {"pose", c.pose}});
  }
  return {{"clean", r.clean()},
          {"gouges", r.gouge_count()},
          {"collisions", r.collision_count()},
          {"worst_gouge", r.worst_gouge ? event_json(*r.worst_gouge) : json()},
          {"worst_collision", r.worst_collision ? event_json(*r.worst_collision) : json()},
          {"part_clearance", clearances},
          {"poses_checked", r.poses_checked},
          {"motion_samples_checked", r.motion_samples_checked},
          {"poses_by_symmetry", r.poses_by_symmetry},
          {"moves_by_symmetry", r.moves_by_symmetry},
          {"ball_sample_spacing_mm", r.ball_sample_spacing_mm},
          {"events_total", r.events.size()},
          {"events", events}};
}

/// The files as report.json lists them: name relative to the output folder and size, as staged in `dir`.
json files_json(const std::vector<fs::path>& names, const fs::path& dir) {
  json files = json::array();
  for (const auto& f : names) files.push_back({{"path", f.generic_string()}, {"bytes", fs::file_size(dir / f)}});
  return files;
}

json summary_json(const OperationSummary& s, const fs::path& staged) {
  const json files = files_json(s.files, staged);
  // A figure of a simulation that never ran is absent (null), not a perfect score.
  const auto simulated = [&](auto value) { return s.verified ? json(value) : json(); };
  // Nor is a figure of a program that was never posted (an operation whose check failed).
  const auto posted = [&](auto value) { return s.posted ? json(value) : json(); };
  const bool rough = s.kind == "rough";  // a roughing has layers and rings, no band
  // A roughing's and a semi-finishing's simulated figures are against their target, a finishing's against the band.
  const bool to_target = s.kind != "finish";
  return {{"name", s.name},
          {"part", s.part},
          {"kind", s.kind},
          {"ok", s.ok},
          {"error", s.error},
          {"input_error", s.input_error},
          {"passes", s.passes},
          {"poses", s.poses},
          {"screw_moves", s.screw_moves},
          {"scallop_target_mm", rough ? json() : json(s.scallop_target_mm)},
          {"stepover_mm", s.stepover_mm},
          {"stock_to_leave_mm", s.stock_to_leave_mm},
          {"layers", rough ? json(s.layers) : json()},
          {"rings", rough ? json(s.rings) : json()},
          {"cut_length_mm", s.cut_length_mm},
          {"rapid_length_mm", s.rapid_length_mm},
          {"machining_time_min", s.machining_time_min},
          {"min_band_fraction", rough ? json() : json(s.min_band_fraction)},
          {"max_root_residual_mm", rough ? json() : json(s.max_root_residual_mm)},
          {"worst_gouge_mm", s.worst_gouge_mm},
          {"min_body_clearance_mm", s.min_body_clearance_mm},
          {"gouge_events", s.gouge_events},
          {"collision_events", s.collision_events},
          {"poses_dropped", s.poses_dropped},
          {"poses_lifted", s.poses_lifted},
          {"findings", s.findings},
          {"machine", s.machine},
          {"blocks", posted(s.blocks)},
          {"gcode_bytes", posted(s.gcode_bytes)},
          {"max_post_deviation_mm", posted(s.max_post_deviation_mm)},
          {"arc_blocks", posted(s.arc_blocks)},
          {"blocks_saved_by_arcs", posted(s.blocks_saved_by_arcs)},
          {"exact_stops", posted(s.exact_stops)},
          {"path_tolerance_mm", posted(s.path_tolerance_mm)},
          {"cycle_time_min", posted(s.cycle_time_min)},
          {"verified", s.verified},
          {"simulated_max_gouge_mm", simulated(s.sim_max_gouge_mm)},
          {"simulated_max_scallop_mm", to_target ? json() : simulated(s.sim_max_scallop_mm)},
          {"simulated_mean_scallop_mm", to_target ? json() : simulated(s.sim_mean_scallop_mm)},
          {"simulated_root_residual_mm", to_target ? json() : simulated(s.sim_root_residual_mm)},
          {"simulated_root_residual_capped", to_target ? json() : simulated(s.sim_root_residual_capped)},
          {"simulated_uncut_band_area_mm2", to_target ? json() : simulated(s.sim_uncut_band_area_mm2)},
          {"simulated_max_left_mm", to_target ? simulated(s.sim_max_left_mm) : json()},
          {"simulated_mean_left_mm", to_target ? simulated(s.sim_mean_left_mm) : json()},
          {"simulated_removed_mm3", simulated(s.sim_removed_mm3)},
          {"simulated_air_cut_fraction", to_target ? simulated(s.sim_air_cut_fraction) : json()},
          {"simulated_max_axial_engagement_mm", to_target ? simulated(s.sim_max_axial_engagement_mm) : json()},
          {"simulated_max_radial_engagement_mm", to_target ? simulated(s.sim_max_radial_engagement_mm) : json()},
          {"simulated_max_plunge_mm", to_target ? simulated(s.sim_max_plunge_mm) : json()},
          {"simulated_steepest_descent_deg", to_target ? simulated(s.sim_steepest_descent_deg) : json()},
          {"simulated_material_from", s.verified ? json(s.material_from) : json()},
          {"simulated_rapid_hits", simulated(s.sim_rapid_hits)},
          {"simulated_most_left_xy_mm", s.verified ? json::array({s.sim_most_left_x_mm, s.sim_most_left_y_mm}) : json()},
          {"files", files}};
}

/// The checker of each part, built once and shared by the operations on that part.
class Checkers {
 public:
  explicit Checkers(const Job& job) : job_(job) {}
  const collision::GougeChecker& of(surface::PartKind kind) {
    auto& slot = checkers_[kind];
    if (!slot) {
      surface::PartFaces part = part_faces(job_, kind);
      meshes_[kind] = mesh::tessellate(part);
      slot = std::make_unique<collision::GougeChecker>(std::move(part), meshes_[kind]);
    }
    return *slot;
  }
  /// The meshes of the parts checked so far, by part kind.
  const std::map<surface::PartKind, mesh::TessellationResult>& meshes() const { return meshes_; }

 private:
  const Job& job_;
  std::map<surface::PartKind, std::unique_ptr<collision::GougeChecker>> checkers_;
  std::map<surface::PartKind, mesh::TessellationResult> meshes_;
};

/// Deviation allowed between the simulated tool motion and the exact one, which sets the motion sampling step
/// [mm]: 0.1 um, far below any scallop target.
constexpr double kMotionSamplingErrorMm = 1e-4;

/// Simulation error allowed on top of the scallop target: the motion sampling and the grid (cell^2 / 8R).
double simulation_error_mm(const verify::SimulationOptions& o, double R) {
  return kMotionSamplingErrorMm + o.cell_mm * o.cell_mm / (8.0 * R);
}

/// Writes a simulation's <op>.deviation.json, .vti and .png and adds it to the setup sheet: `deviation_mm` per cell of
/// `field`, coloured from the gouge tolerance below to `upper_scale_mm` above.
void write_deviation(const Operation& op, const json& report, const verify::HeightField& field,
                     const std::vector<float>& deviation_mm, double upper_scale_mm, OperationSummary& s, Staging& staging,
                     SheetBuilder& sheet) {
  const fs::path file = staging.file(op.name + ".deviation.json");
  core::write_file_atomically(file, report.dump(1) + "\n");
  s.files.push_back(file.filename());
  const preview::GridValues grid{field.nx, field.ny, field.x0_mm, field.y0_mm, field.cell_mm, deviation_mm, field.z_mm};
  const fs::path vti = staging.file(op.name + ".deviation.vti");
  const fs::path png = staging.file(op.name + ".deviation.png");
  preview::write_deviation_vti(vti, grid);
  s.files.push_back(vti.filename());
  preview::write_deviation_png(png, grid, op.check.gouge_tolerance_mm, upper_scale_mm);
  s.files.push_back(png.filename());
  sheet.add_deviation(op.name, report_html::drawn_deviation(field.nx, field.ny, field.x0_mm, field.y0_mm, field.cell_mm,
                                                            deviation_mm, field.z_mm, op.check.gouge_tolerance_mm,
                                                            upper_scale_mm, sheet.options()));
}

/// A part's material model through the job's simulated operations: each cuts what the ones before it left.
struct Material {
  verify::HeightField field;
  std::string from;            ///< what it is now: "blank", "design + verify_allowance_mm", or the last operation's name
  bool assumed = false;        ///< it began as the design + an allowance (no roughing): an uncut root is at least that
  double resolution_mm = 0.0;  ///< the coarsest grid it was cut on [mm]
};
using Materials = std::map<surface::PartKind, Material>;

/// The part's material model as `op` finds it, on op's grid. The first simulated operation of a part begins it: a
/// roughing from the part's [[stock]], any other from the design plus its verify_allowance_mm (a part assumed finished
/// to that before it). A model of another grid is carried over by verify::resample.
Material& material_for(const Job& job, const Operation& op, const surface::PartFaces& part, Materials& materials,
                       const core::Execution& execution) {
  auto it = materials.find(op.part);
  if (it == materials.end()) {
    Material fresh;
    if (op.kind == OperationKind::Rough) {
      fresh.field = verify::make_blank(part, *job.stock_of(op.part), op.simulation, execution);
      fresh.from = "blank";
    } else {
      fresh.field = verify::make_stock(part, op.simulation, execution);
      fresh.from = "design + verify_allowance_mm";
      fresh.assumed = true;
    }
    fresh.resolution_mm = op.simulation.cell_mm;
    it = materials.emplace(op.part, std::move(fresh)).first;
  } else if (it->second.field.cell_mm != op.simulation.cell_mm) {
    it->second.field = verify::resample(it->second.field, part, op.simulation, execution);
    it->second.resolution_mm = std::max(it->second.resolution_mm, op.simulation.cell_mm);
  }
  return it->second;
}

/// The program's motion as the machine runs it: the program as posted (with the tool length it was posted with), its
/// joints interpolated block to block, through its forward kinematics.
verify::ProgramMotion machine_motion(const Operation& op, const toolpath::Tool& tool, const post::MachineProgram& program,
                                     double step_mm, double rise_mm, const core::Execution& execution) {
  const double tool_length_mm = toolpath::overall_length_mm(tool);  // as post_settings gives it to the post
  return verify::positions_along(program, op.machine, toolpath::corner_radius_of(tool), step_mm, tool_length_mm,
                                 execution, rise_mm);
}

/// Fails the operation on a rapid that meets material (the first in program order) and lists every one for the report.
json rapid_hits_json(const verify::ProgramCut& cut, const Material& before, OperationSummary& s) {
  json hits = json::array();
  for (const verify::RapidHit& h : cut.rapid_hits) {
    hits.push_back({{"motion_block", h.block + 1}, {"cl_point_mm", {h.center_mm.x(), h.center_mm.y(), h.center_mm.z()}},
                    {"depth_mm", h.depth_mm}});
  }
  s.sim_rapid_hits = static_cast<int>(cut.rapid_hits.size());
  if (s.ok && !cut.rapid_hits.empty()) {
    const verify::RapidHit& h = cut.rapid_hits.front();
    s.ok = false;
    s.error = fmt::format("a rapid (G0: the program's motion block {}, counted from 1) meets {:.3f} mm of the material "
                          "left by {} at CL ({:.3f}, {:.3f}, {:.3f}) mm",
                          h.block + 1, h.depth_mm, before.from, h.center_mm.x(), h.center_mm.y(), h.center_mm.z());
  }
  return hits;
}

/// The material of a model above z = 0 over the face's cells [mm^3] (differences of it are what an operation removed).
double material_volume_mm3(const verify::HeightField& field) {
  double sum = 0.0;
  for (const double z : field.z_mm) sum += std::isnan(z) ? 0.0 : z;
  return sum * field.cell_mm * field.cell_mm;
}

/// Simulates the operation's cut, adds its figures to the summary, writes the deviation report.
void simulate(const Operation& op, const toolpath::Tool& tool, const surface::PartFaces& part,
              const post::MachineProgram& program, Material& material, const core::Execution& execution,
              OperationSummary& s, Staging& staging, SheetBuilder& sheet) {
  const auto t0 = std::chrono::steady_clock::now();
  const double R = tool.radius_mm;
  verify::HeightField& stock = material.field;
  s.material_from = material.from;
  const double step_mm = verify::motion_step_mm(R, kMotionSamplingErrorMm);
  const double before_mm3 = material_volume_mm3(stock);
  const verify::ProgramCut program_cut =
      verify::cut_program(stock, tool, machine_motion(op, tool, program, step_mm, core::unbounded, execution),
                          op.simulation, op.check.gouge_tolerance_mm, execution);
  const verify::CutStats& cut = program_cut.stats;
  const double r0 = op.plan.r_min_mm.value_or(part.r_inner_mm);
  const double r1 = op.plan.r_max_mm.value_or(part.r_outer_mm);
  // The regions are a temporary: freed once the deviation is measured.
  const verify::DeviationReport d = verify::deviation(
      stock, part, op.simulation,
      verify::reachable_band(stock, part, R, toolpath::selected_flanks(part, op.plan.flanks), r0, r1, execution),
      execution);
  s.verified = true;
  s.sim_max_gouge_mm = d.max_gouge_mm;
  s.sim_max_scallop_mm = d.max_scallop_mm;
  s.sim_mean_scallop_mm = d.mean_scallop_mm;
  s.sim_removed_mm3 = before_mm3 - material_volume_mm3(stock);
  s.sim_root_residual_mm = d.max_outside_band_mm;
  s.sim_most_left_x_mm = d.max_outside_band_xy.x();
  s.sim_most_left_y_mm = d.max_outside_band_xy.y();
  s.sim_root_residual_capped = d.outside_band_capped && material.assumed;
  s.sim_uncut_band_area_mm2 = d.uncut_band_area_mm2;
  s.sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double scallop_limit = op.plan.scallop_mm + simulation_error_mm(op.simulation, R);
  const json rapids = rapid_hits_json(program_cut, material, s);
  if (s.ok && d.max_gouge_mm > op.check.gouge_tolerance_mm) {
    s.ok = false;
    s.error = fmt::format("simulated gouge {:.3f} um exceeds the gouge tolerance {:.3f} um", 1e3 * d.max_gouge_mm,
                          1e3 * op.check.gouge_tolerance_mm);
  } else if (s.ok && d.max_scallop_mm > scallop_limit) {
    s.ok = false;
    s.error = fmt::format("simulated scallop {:.3f} um exceeds the target {:.3f} um plus the simulation error",
                          1e3 * d.max_scallop_mm, 1e3 * op.plan.scallop_mm);
  }
  const json report = {{"cell_mm", op.simulation.cell_mm},
                       {"material_from", material.from},
                       {"material_resolution_mm", material.resolution_mm},
                       {"stock_allowance_mm", op.simulation.stock_allowance_mm},
                       {"cells", d.cells},
                       {"band_cells", d.band_cells},
                       {"max_gouge_mm", d.max_gouge_mm},
                       {"worst_gouge_xy_mm", {d.worst_gouge_xy.x(), d.worst_gouge_xy.y()}},
                       {"max_scallop_mm", d.max_scallop_mm},
                       {"mean_scallop_mm", d.mean_scallop_mm},
                       {"scallop_limit_mm", scallop_limit},
                       {"root_residual_mm", d.max_outside_band_mm},
                       {"root_residual_capped_by_allowance", s.sim_root_residual_capped},
                       {"uncut_band_cells", d.uncut_band_cells},
                       {"uncut_band_area_mm2", d.uncut_band_area_mm2},
                       {"removed_mm3", s.sim_removed_mm3},
                       {"symmetry_order", cut.symmetry_order},
                       {"periodic_positions", cut.periodic_positions},
                       {"other_positions", cut.other_positions},
                       {"rapids_checked_in_order", program_cut.rapids_checked_in_order},
                       {"rapid_hits", rapids}};
  write_deviation(op, report, stock, d.deviation_mm, scallop_limit, s, staging, sheet);
  material.from = op.name;
}

/// Simulates a roughing or a semi-finishing on its part's material model (the program as the machine runs it, with the
/// real tool) and measures what it leaves against its target, the design offset by the stock to leave: a cut below it
/// by more than the gouge tolerance fails the operation. The motion is sampled within half the gouge tolerance (the staircase of a flat
/// bottom, the cusp of the end along the motion).
void simulate_to_target(const Operation& op, const toolpath::Tool& tool, const surface::PartFaces& part,
                    const post::MachineProgram& program, Material& material, const core::Execution& execution,
                    OperationSummary& s, Staging& staging, SheetBuilder& sheet) {
  const auto t0 = std::chrono::steady_clock::now();
  // Without the symmetry: every position cuts in the program's order, so what each one removes is its engagement.
  verify::SimulationOptions sim = op.simulation;
  sim.measure_engagement = true;
  verify::HeightField& field = material.field;
  s.material_from = material.from;
  const double before_mm3 = material_volume_mm3(field);
  const std::vector<float> before(field.z_mm.begin(), field.z_mm.end());  // what this operation is measured on
  const double error_mm = 0.5 * op.check.gouge_tolerance_mm;
  const double curvature_radius = tool.shape == toolpath::ToolShape::Flat ? tool.radius_mm : toolpath::corner_radius_of(tool);
  const double step_mm = verify::motion_step_mm(curvature_radius, error_mm);
  // A flat bottom's staircase needs the tip's rise bounded too; a ball's sweep between samples is bounded by the step
  // in every direction.
  const double rise_mm = tool.shape == toolpath::ToolShape::Ball ? core::unbounded : error_mm;
  verify::ProgramMotion motion = machine_motion(op, tool, program, step_mm, rise_mm, execution);
  const std::size_t n_positions = motion.positions.size();
  const verify::ProgramCut program_cut =
      verify::cut_program(field, tool, std::move(motion), sim, op.check.gouge_tolerance_mm, execution);
  const verify::CutStats& cut = program_cut.stats;
  s.sim_removed_mm3 = before_mm3 - material_volume_mm3(field);
  s.sim_air_cut_fraction = n_positions ? 1.0 - static_cast<double>(cut.cutting_positions) / static_cast<double>(n_positions) : 0.0;
  s.sim_max_axial_engagement_mm = cut.max_axial_engagement_mm;
  s.sim_max_radial_engagement_mm = cut.max_radial_engagement_mm;
  s.sim_max_plunge_mm = cut.max_plunge_mm;
  s.sim_steepest_descent_deg = core::rad_to_deg(cut.steepest_descent_rad);
  const verify::TargetDeviation d = verify::deviation_from_target(field, part, op.check.stock_to_leave_mm, &before, execution);
  s.verified = true;
  s.sim_max_gouge_mm = std::max(0.0, -d.min_mm);
  s.sim_max_left_mm = d.max_mm;
  s.sim_most_left_x_mm = d.max_xy.x();
  s.sim_most_left_y_mm = d.max_xy.y();
  s.sim_mean_left_mm = d.mean_mm;
  s.sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const json rapids = rapid_hits_json(program_cut, material, s);
  const bool plunges = op.kind == OperationKind::Rough && s.sim_max_plunge_mm > op.max_plunge_mm;
  if (s.ok && s.sim_max_gouge_mm > op.check.gouge_tolerance_mm) {
    s.ok = false;
    s.error = fmt::format("simulated cut {:.3f} um below the target (the design + {} mm) at ({:.3f}, {:.3f}) mm exceeds "
                          "the gouge tolerance {:.3f} um",
                          1e3 * s.sim_max_gouge_mm, op.check.stock_to_leave_mm, d.min_xy.x(), d.min_xy.y(),
                          1e3 * op.check.gouge_tolerance_mm);
  } else if (s.ok && plunges) {
    s.ok = false;
    s.error = fmt::format("simulated plunge {:.3f} mm straight down (within 5 deg of the axis) into material exceeds "
                          "max_plunge_mm = {} mm",
                          s.sim_max_plunge_mm, op.max_plunge_mm);
  }
  const json report = {{"relative_to", "target: the design offset by stock_to_leave_mm"},
                       {"material_from", material.from},
                       {"material_resolution_mm", material.resolution_mm},
                       {"stock_to_leave_mm", op.check.stock_to_leave_mm},
                       {"cell_mm", op.simulation.cell_mm},
                       {"motion_step_mm", step_mm},
                       {"motion_rise_mm", tool.shape == toolpath::ToolShape::Ball ? json() : json(rise_mm)},
                       {"cells", d.cells},
                       {"min_mm", d.min_mm},
                       {"min_xy_mm", {d.min_xy.x(), d.min_xy.y()}},
                       {"max_left_mm", d.max_mm},
                       {"max_left_xy_mm", {d.max_xy.x(), d.max_xy.y()}},
                       {"mean_left_mm", d.mean_mm},
                       {"removed_mm3", s.sim_removed_mm3},
                       {"positions", n_positions},
                       {"cutting_positions", cut.cutting_positions},
                       {"air_cut_fraction", s.sim_air_cut_fraction},
                       {"max_axial_engagement_mm", s.sim_max_axial_engagement_mm},
                       {"max_radial_engagement_mm", s.sim_max_radial_engagement_mm},
                       {"max_plunge_mm", s.sim_max_plunge_mm},
                       {"steepest_descent_deg", s.sim_steepest_descent_deg},
                       {"rapids_checked_in_order", program_cut.rapids_checked_in_order},
                       {"rapid_hits", rapids}};
  write_deviation(op, report, field, d.deviation_mm, op.check.stock_to_leave_mm, s, staging, sheet);
  material.from = op.name;
}

/// The origin the operation's toolpath file carries and its program is posted from: origin_of() and the setup
/// sheet's lines of the program header (part, setup, tool, stock, the job's tools).
ToolpathOrigin posting_origin(const Job& job, const Operation& op, const SheetBuilder& sheet) {
  ToolpathOrigin o = origin_of(job, op);
  o.header_part = physical_part_name(op.part);
  o.setup = setup_description(op);
  o.tool_text = tool_description(job, op);
  o.stock = stock_description(sheet.stock(op.part));
  for (const post::ToolTableEntry& t : tool_table_entries(job, [](std::size_t) { return true; })) {
    o.tool_list.push_back(post::tool_table_line(t));
  }
  return o;
}

/// Posts the path for the operation's machine: the program, and the G-code file written to the staging folder.
post::MachineProgram post_operation(const Job& job, const Operation& op, const toolpath::Toolpath& path,
                                    const std::string& version, const SheetBuilder& sheet, OperationSummary& s,
                                    Staging& staging) {
  const ToolpathOrigin origin = posting_origin(job, op, sheet);
  PostSettings settings = post_settings(origin);
  settings.limits = job.limits;
  Posted posted = post_toolpath(path, op.machine, settings, program_header(origin, job.tool_of(op).radius_mm, version));
  s.posted = true;
  s.blocks = posted.program.stats.motion_blocks;
  s.gcode_bytes = posted.gcode.size();
  s.max_post_deviation_mm = posted.program.stats.max_tip_deviation_mm;
  s.arc_blocks = posted.program.stats.arc_blocks;
  s.blocks_saved_by_arcs = posted.program.stats.chords_replaced - posted.program.stats.arc_blocks;
  s.exact_stops = posted.cycle_time.exact_stops;
  s.cycle_time_min = posted.cycle_time.total_s / 60.0;
  s.path_tolerance_mm = settings.path_tolerance_mm;
  const fs::path file = staging.file(op.name + "." + op.machine.dialect.extension);
  core::write_file_atomically(file, posted.gcode);
  s.files.push_back(file.filename());
  return std::move(posted.program);
}

/// The job's report, published last: it vouches for the files it lists.
const std::string kReport = "report.json";
const std::string kSheet = "report.html";

/// Every name a run of the job can make in its folder (whether this run makes it or not).
std::vector<fs::path> output_names(const Job& job) {
  std::vector<fs::path> names = {"preview.vtm", "tool.tbl", kSheet};
  for (const Operation& op : job.operations) {
    for (const char* suffix : {".toolpath.csv", ".gouge.json", ".deviation.json", ".deviation.vti", ".deviation.png"}) {
      names.emplace_back(op.name + suffix);
    }
    names.emplace_back(op.name + "." + op.machine.dialect.extension);
    names.emplace_back("preview_" + preview::file_name_part(op.name) + ".png");
  }
  return names;
}

/// Counts and announces the steps of a run.
class Steps {
 public:
  Steps(const core::Execution& execution, int count) : execution_(execution), count_(count) {}
  void begin(const std::string& name) { execution_.begin_step({++number_, count_, name}); }

 private:
  const core::Execution& execution_;
  int count_;
  int number_ = 0;
};

/// Whether the run simulates the operation's cut: verify = true, or every operation under helicam verify.
bool simulated(const Operation& op, const RunOptions& options) { return options.verify_all || op.verify; }

/// The steps of one operation: plan, check, and (when posted) post and simulate.
int operation_steps(const Operation& op, const RunOptions& options) {
  return 2 + (options.post ? 1 : 0) + (options.post && simulated(op, options) ? 1 : 0);
}

/// Plans a finishing operation and checks it with its gouge response; false (s.error set) when nothing was planned.
bool plan_finish(const Job& job, const Operation& op, const collision::GougeChecker& checker, const toolpath::Tool& tool,
                 const core::Execution& execution, Steps& steps, OperationSummary& s, collision::ResponseResult& checked) {
  toolpath::PlanOptions plan = op.plan;
  plan.gouge_tolerance_mm = op.check.gouge_tolerance_mm;
  plan.linking.link_gouge_tolerance_mm = std::min(plan.linking.link_gouge_tolerance_mm, op.check.gouge_tolerance_mm);
  if (op.axis == AxisChoice::Auto) {
    toolpath::ClearanceSearch search;
    search.base = toolpath::GrooveBisector{};
    search.clearance = collision::ToolClearance(checker, tool, op.check);
    search.required_clearance_mm = op.check.clearance_mm;
    plan.axis = search;
  }
  steps.begin("plan " + op.name);
  // A semi-finishing plans for the ball grown by its stock to leave, whose centre on the design is the ball's on the
  // design offset by it; the path then carries the real ball, its contacts moved onto the offset surface.
  const double s_mm = op.check.stock_to_leave_mm;
  toolpath::PlanResult planned =
      plan_within(job.limits, op.name, checker.part(), s_mm > 0.0 ? toolpath::grown_tool(tool, s_mm) : tool, plan, execution);
  if (s_mm > 0.0) {
    planned.path.ball_radius_mm = tool.radius_mm;
    for (toolpath::Pose& p : planned.path.poses) {
      if (p.flank >= 0) p.contact_mm = p.center_mm + (p.contact_mm - p.center_mm) * (tool.radius_mm / (tool.radius_mm + s_mm));
    }
  }
  for (const auto& p : planned.problems) s.findings.push_back(core::format(p));
  s.min_band_fraction = 1.0;
  for (const auto& f : planned.reach.flanks) s.min_band_fraction = std::min(s.min_band_fraction, f.min_fraction);
  for (const auto& r : planned.reach.roots) s.max_root_residual_mm = std::max(s.max_root_residual_mm, r.max_residual_mm);
  if (!planned.ok) {
    s.error = s.findings.empty() ? "no toolpath could be planned" : s.findings.front();
    return false;
  }
  steps.begin("check " + op.name);
  s.passes = planned.stats.passes;
  s.scallop_target_mm = op.plan.scallop_mm;
  s.stepover_mm = planned.stats.stepover_mm;
  s.stock_to_leave_mm = s_mm;
  checked = collision::respond(checker, planned.path, tool, op.check, op.response, plan.linking, execution);
  return true;
}

/// Plans a roughing operation from the part's blank and checks it against the design offset by its stock to leave
/// (the check fails on any event: a roughing is not corrected); false (s.error set) when nothing was planned.
bool plan_roughing(const Job& job, const Operation& op, const collision::GougeChecker& checker, const toolpath::Tool& tool,
                   const core::Execution& execution, Steps& steps, OperationSummary& s, collision::ResponseResult& checked) {
  steps.begin("plan " + op.name);
  const surface::Stock* blank = job.stock_of(op.part);
  if (!blank) {  // the job reader refuses this: a roughing needs its part's [[stock]]
    s.error = "no [[stock]] for part " + surface::part_name(op.part);
    return false;
  }
  toolpath::RoughPlan planned;
  try {
    planned = toolpath::plan_rough(checker.part(), *blank, tool, op.rough, execution);
  } catch (const core::InvalidInput& e) {
    s.error = core::format(e.diagnostics().front());
    s.input_error = true;
    return false;
  }
  steps.begin("check " + op.name);
  s.passes = static_cast<int>(planned.path.passes.size());
  s.stepover_mm = planned.stepover_mm;
  s.layers = static_cast<int>(planned.layer_tip_z_mm.size());
  s.rings = static_cast<int>(planned.ring_radii_mm.size());
  s.stock_to_leave_mm = op.check.stock_to_leave_mm;
  checked.report = collision::check_toolpath(checker, planned.path, tool, op.check, execution);
  checked.after = checked.report;
  checked.ok = checked.report.clean();
  if (!checked.ok) checked.error = collision::describe(*checked.report.worst());
  checked.path = std::move(planned.path);
  return true;
}

OperationSummary run_operation(const Job& job, const Operation& op, Checkers& checkers, Materials& materials,
                               Staging& staging, const RunOptions& options, preview::JobPreview& shown, SheetBuilder& sheet,
                               Steps& steps) {
  const core::Execution& execution = options.execution;
  OperationSummary s;
  s.name = op.name;
  s.part = surface::part_name(op.part);
  s.kind = operation_kind_name(op.kind);
  s.machine = op.machine.name;
  const toolpath::Tool& tool = job.tool_of(op);
  const collision::GougeChecker& checker = checkers.of(op.part);

  collision::ResponseResult checked;
  const bool planned = op.kind == OperationKind::Rough
                           ? plan_roughing(job, op, checker, tool, execution, steps, s, checked)
                           : plan_finish(job, op, checker, tool, execution, steps, s, checked);
  if (!planned) return s;
  const collision::GougeReport& found = checked.report;
  s.gouge_events = found.gouge_count();
  s.collision_events = found.collision_count();
  s.worst_gouge_mm = found.worst_gouge ? found.worst_gouge->depth_mm : 0.0;
  s.min_body_clearance_mm = core::unbounded;
  for (const auto& c : checked.after.part_clearance) {
    if (c.body != toolpath::ToolPart::End && c.body != toolpath::ToolPart::Flute) {
      s.min_body_clearance_mm = std::min(s.min_body_clearance_mm, c.min_clearance_mm);
    }
  }
  s.poses_dropped = checked.poses_dropped;
  s.poses_lifted = checked.poses_lifted;
  s.ok = checked.ok;
  if (!checked.ok) s.error = checked.error.empty() ? "the corrected path still gouges or collides" : checked.error;

  const toolpath::Toolpath& path = checked.path;
  sheet.add_operation(op, path);
  s.poses = static_cast<int>(path.poses.size());
  s.screw_moves = static_cast<int>(
      std::count_if(path.moves.begin(), path.moves.end(), [](const auto& m) { return std::holds_alternative<toolpath::ScrewMove>(m); }));
  measure_lengths(path, s);
  s.machining_time_min = s.cut_length_mm / op.feed_mm_per_min + s.rapid_length_mm / op.rapid_mm_per_min;

  json gouge = report_json(found);
  gouge["after_response"] = report_json(checked.after);
  const fs::path gouge_file = staging.file(op.name + ".gouge.json");
  core::write_file_atomically(gouge_file, gouge.dump(1) + "\n");
  s.files.push_back(gouge_file.filename());
  const bool clean = s.ok;
  if (clean && options.post) {
    const fs::path path_file = staging.file(op.name + ".toolpath.csv");
    core::write_file_atomically(path_file, toolpath_csv(path, posting_origin(job, op, sheet)));
    s.files.push_back(path_file.filename());
    try {
      steps.begin("post " + op.name);
      const post::MachineProgram program = post_operation(job, op, path, options.version, sheet, s, staging);
      if (simulated(op, options)) {
        steps.begin("simulate " + op.name);
        Material& material = material_for(job, op, checker.part(), materials, execution);
        if (op.kind != OperationKind::Finish) {
          simulate_to_target(op, tool, checker.part(), program, material, execution, s, staging, sheet);
        } else {
          simulate(op, tool, checker.part(), program, material, execution, s, staging, sheet);
        }
      }
    } catch (const core::LimitExceeded&) {
      throw;  // a resource bound stops the whole job, nothing written
    } catch (const core::InvalidInput& e) {
      // A pose the machine cannot reach is this operation's failure, named in its report.
      s.ok = false;
      s.input_error = true;
      s.error = "post for " + op.machine.name + ": " + core::format(e.diagnostics().front());
    }
    if (!s.ok) {
      // Never hand out a program that fails its checks: the reports stay, the G-code goes.
      const fs::path program_file = op.name + "." + op.machine.dialect.extension;
      fs::remove(staging.file(program_file.string()));
      s.files.erase(std::remove(s.files.begin(), s.files.end(), program_file), s.files.end());
    }
  }
  if (options.preview) {  // last: the path moves into the preview (one copy of it, not two, through the simulation)
    preview::OperationPreview view;
    view.name = op.name;
    view.tool = tool;
    for (const toolpath::PassInfo& pass : checked.path.passes) {  // the tool at the start of a few passes
      if (view.tool_poses.size() < 4) view.tool_poses.push_back(pass.first_pose);
    }
    view.toolpath = std::move(checked.path);
    view.report = std::move(checked.after);
    shown.operations.push_back(std::move(view));
  }
  return s;
}

}  // namespace

bool RunResult::ok() const {
  return std::all_of(operations.begin(), operations.end(), [](const OperationSummary& s) { return s.ok; });
}

RunResult run_job(const Job& job, const fs::path& out_dir, const RunOptions& options) {
  if (options.png && !preview::display_available()) {
    throw core::IoError("PNG pictures are drawn on a private Xvfb and it could not be started; install Debian's "
                        "xvfb (scripts/setup.sh does)");
  }
  int count = 1;  // the report
  for (const Operation& op : job.operations) count += operation_steps(op, options);
  if (options.preview) count += options.png ? 2 : 1;
  Steps steps(options.execution, count);

  Staging staging(out_dir);
  preview::JobPreview shown;
  Checkers checkers(job);
  SheetBuilder sheet(job);
  RunResult result;
  json ops = json::array();
  // Each part's material model lives from its first simulated operation to its last; an operation that is not
  // simulated (verify = false under run, or a failed check) ends it, and the next simulated one begins it again.
  Materials materials;
  std::map<surface::PartKind, std::size_t> last_simulated;
  for (std::size_t i = 0; i < job.operations.size(); ++i) {
    if (simulated(job.operations[i], options)) last_simulated[job.operations[i].part] = i;
  }
  std::map<surface::PartKind, PartSummary> parts;  // the chain of each part's model so far
  std::vector<surface::PartKind> part_order;
  for (std::size_t i = 0; i < job.operations.size(); ++i) {
    const Operation& op = job.operations[i];
    const bool begins = !materials.contains(op.part);
    result.operations.push_back(run_operation(job, op, checkers, materials, staging, options, shown, sheet, steps));
    const OperationSummary& s = result.operations.back();
    ops.push_back(summary_json(s, staging.dir()));
    ops.back()["settings"] = operation_settings_json(op);
    const auto last = last_simulated.find(op.part);
    if (!s.verified || (last != last_simulated.end() && last->second == i)) materials.erase(op.part);
    if (!s.verified) {
      parts.erase(op.part);
      continue;
    }
    PartSummary& part = parts[op.part];
    if (begins) {
      part = PartSummary{};
      part.part = s.part;
      part.begun_from = s.material_from;
    }
    if (std::find(part_order.begin(), part_order.end(), op.part) == part_order.end()) part_order.push_back(op.part);
    part.operations.push_back(op.name);
    const bool finish = op.kind == OperationKind::Finish;
    part.relative_to = finish ? "design" : "target";
    part.stock_to_leave_mm = op.check.stock_to_leave_mm;
    part.max_gouge_mm = s.sim_max_gouge_mm;
    part.max_scallop_mm = finish ? s.sim_max_scallop_mm : 0.0;
    part.mean_scallop_mm = finish ? s.sim_mean_scallop_mm : 0.0;
    part.most_left_mm = finish ? s.sim_root_residual_mm : s.sim_max_left_mm;
    part.most_left_x_mm = s.sim_most_left_x_mm;
    part.most_left_y_mm = s.sim_most_left_y_mm;
    part.ok = part.ok && s.ok;
  }
  json parts_json = json::array();
  for (const surface::PartKind kind : part_order) {
    const auto it = parts.find(kind);
    if (it == parts.end()) continue;  // its chain ended with an operation that was not simulated
    const PartSummary& p = it->second;
    result.parts.push_back(p);
    const bool finish = p.relative_to == "design";
    parts_json.push_back({{"part", p.part},
                          {"operations", p.operations},
                          {"begun_from", p.begun_from},
                          {"relative_to", p.relative_to},
                          {"stock_to_leave_mm", p.stock_to_leave_mm},
                          {"max_gouge_mm", p.max_gouge_mm},
                          {"max_scallop_mm", finish ? json(p.max_scallop_mm) : json()},
                          {"mean_scallop_mm", finish ? json(p.mean_scallop_mm) : json()},
                          {"most_left_mm", p.most_left_mm},
                          {"most_left_xy_mm", {p.most_left_x_mm, p.most_left_y_mm}},
                          {"deviation_file", p.operations.back() + ".deviation.json"},
                          {"ok", p.ok}});
  }
  std::vector<fs::path> job_files;
  if (options.preview) {
    steps.begin("preview");
    for (const auto& [kind, tess] : checkers.meshes()) {
      shown.parts.push_back({surface::part_name(kind), tess.mesh, tess.triangle_faces});
      if (const mesh::TriMesh* stock = sheet.stock_mesh(kind)) shown.stocks.push_back({surface::part_name(kind), *stock});
    }
    const preview::JobPreviewFiles written = preview::write_job_preview(staging.dir(), "preview", shown);
    job_files.push_back(fs::relative(written.multiblock, staging.dir()));
    for (const fs::path& piece : written.pieces) job_files.push_back(fs::relative(piece, staging.dir()));
    if (options.png) {
      steps.begin("render");
      // One picture per operation, with only the part it cuts (the parts share one frame).
      for (std::size_t i = 0; i < job.operations.size() && i < shown.operations.size(); ++i) {
        const std::string part = surface::part_name(job.operations[i].part);
        preview::JobPreview one;
        for (const auto& p : shown.parts) {
          if (p.name == part) one.parts.push_back(p);
        }
        one.operations.push_back(shown.operations[i]);
        const std::string name = "preview_" + preview::file_name_part(job.operations[i].name) + ".png";
        preview::render_png(staging.file(name), one, options.render);
        job_files.emplace_back(name);
      }
    }
  }
  steps.begin("report");
  // The tool table of the LinuxCNC programs this run wrote (none for an operation whose check failed).
  const std::vector<post::ToolTableEntry> linuxcnc_tools = tool_table_entries(job, [&](std::size_t i) {
    return i < result.operations.size() && result.operations[i].posted && job.operations[i].machine.dialect.name == "linuxcnc";
  });
  if (options.post && !linuxcnc_tools.empty()) {
    core::write_file_atomically(staging.file("tool.tbl"), post::linuxcnc_tool_table(linuxcnc_tools));
    job_files.emplace_back("tool.tbl");
  }
  // What an earlier run left in the folder and this run does not make again goes: no file stays that this
  // report does not vouch for. Taken once everything but the report and the sheet is staged; the sheet, written
  // after the report it shows, is this run's too.
  std::vector<fs::path> stale = staging.stale_outputs(output_names(job), kReport);
  std::erase(stale, fs::path(kSheet));
  json removed = json::array();
  for (const fs::path& f : stale) removed.push_back(f.generic_string());
  result.report = {{"job", job.source},
                   {"helicam_version", options.version},
                   {"design", to_json(drive::summarize(job.design))},
                   {"setups", sheet.setups_json()},
                   {"tools", tools_json(job)},
                   {"operations", ops},
                   {"parts", parts_json},
                   {"files", files_json(job_files, staging.dir())},
                   {"removed_files", removed},
                   {"ok", result.ok()}};
  core::write_file_atomically(staging.file(kReport), result.report.dump(1) + "\n");
  core::write_file_atomically(staging.file(kSheet), sheet.html(result.report));
  staging.publish(stale, kReport);
  return result;
}

}  // namespace helicam::job
