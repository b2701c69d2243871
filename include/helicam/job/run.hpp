#pragma once
/// \file One job end to end: for every operation, plan the finishing toolpath on the exact faces, check it
/// for gouges and tool-body collisions on the part's mesh (exact distances), respond as the operation says,
/// and write its toolpath and gouge report; then report.json for the whole job. Files are published together.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "helicam/core/execution.hpp"
#include "helicam/job/job_file.hpp"
#include "helicam/preview/render_png.hpp"

namespace helicam::job {

/// One operation's figures, as `helicam run` prints them and report.json holds them.
struct OperationSummary {
  std::string name;
  std::string part;                    ///< "wave_generator", "end_face_gear"
  std::string kind;                    ///< "finish", "rough" or "semi_finish" (operation_kind_name)
  bool ok = false;                     ///< planned, and clean after the operation's gouge response
  std::string error;                   ///< why not, when !ok
  bool input_error = false;            ///< the failure is bad input (a pose the machine cannot reach), not a check
  int passes = 0;
  int poses = 0;
  int screw_moves = 0;
  double scallop_target_mm = 0.0;      ///< the scallop height the stepover is planned for [mm]
  double stepover_mm = 0.0;
  double stock_to_leave_mm = 0.0;      ///< what the operation leaves above the design [mm] (a finish: 0)
  int layers = 0;                      ///< a roughing's layers
  int rings = 0;                       ///< a roughing's rings per layer
  double cut_length_mm = 0.0;          ///< ball-centre length of every move but rapids: passes, links, plunges, retracts [mm]
  double rapid_length_mm = 0.0;        ///< length of rapid moves [mm]
  double machining_time_min = 0.0;     ///< at the operation's feed and rapid speeds [min]
  double min_band_fraction = 0.0;      ///< smallest reachable fraction of a selected flank's width over the radii
  double max_root_residual_mm = 0.0;   ///< material the ball leaves in the roots [mm]
  double worst_gouge_mm = 0.0;         ///< deepest ball/flute intrusion below the exact surface [mm] (<= 0: none)
  double min_body_clearance_mm = 0.0;  ///< smallest clearance of neck/shank/holder to the part [mm]
  std::size_t gouge_events = 0;
  std::size_t collision_events = 0;
  std::size_t poses_dropped = 0;       ///< by a trim response
  std::size_t poses_lifted = 0;        ///< by a retract response
  std::vector<std::string> findings;   ///< planner findings (axis goal missed, band limits), as text
  std::string machine;                 ///< the machine the G-code is for
  bool posted = false;                 ///< a program was made; the figures below are absent (null) in the report if not
  int blocks = 0;                      ///< motion blocks of the program
  std::size_t gcode_bytes = 0;         ///< size of the G-code file
  double max_post_deviation_mm = 0.0;  ///< largest sampled tool-tip deviation of the controller's interpolation [mm]
  int arc_blocks = 0;                  ///< crest pivots posted as one circular block (G2/G3)
  int blocks_saved_by_arcs = 0;        ///< blocks those arcs save against posting the pivots' chords
  int exact_stops = 0;                 ///< corners the controller follows exactly (every non-tangent corner on LinuxCNC)
  double path_tolerance_mm = 0.0;      ///< the blend tolerance the program states (G64 P ...) [mm]
  double cycle_time_min = 0.0;         ///< estimated cycle time on the machine (axis limits, path mode) [min]
  bool verified = false;               ///< the material removal was simulated
  double sim_max_gouge_mm = 0.0;       ///< simulated: deepest cut below the design (a roughing: below its target) [mm]
  double sim_max_scallop_mm = 0.0;     ///< simulated: most material left in the reachable band [mm]
  double sim_mean_scallop_mm = 0.0;    ///< simulated: mean material left in the band [mm]
  double sim_root_residual_mm = 0.0;   ///< simulated: most material left outside the band, capped by the allowance [mm]
  bool sim_root_residual_capped = false;  ///< the root residual reaches the stock allowance (it is at least that)
  double sim_uncut_band_area_mm2 = 0.0;   ///< band area never touched [mm^2]
  double sim_max_left_mm = 0.0;        ///< simulated roughing: most material left above its target [mm]
  double sim_mean_left_mm = 0.0;       ///< simulated roughing: mean material left above its target [mm]
  double sim_removed_mm3 = 0.0;        ///< simulated: material removed from the part's model over the face [mm^3]
  double sim_air_cut_fraction = 0.0;   ///< simulated roughing: share of the motion samples that removed nothing
  double sim_max_axial_engagement_mm = 0.0;  ///< simulated roughing: the deepest removal by one position at one spot [mm]
  double sim_max_radial_engagement_mm = 0.0; ///< simulated roughing: the widest cut of a lateral step [mm]
  double sim_max_plunge_mm = 0.0;            ///< simulated roughing: the deepest straight plunge into material [mm]
  double sim_steepest_descent_deg = 0.0;     ///< simulated roughing: the steepest descent while cutting [deg]
  std::string material_from;           ///< simulated: what the material model was before it ("blank", "design +
                                       ///< verify_allowance_mm", or the operation that last cut the part)
  int sim_rapid_hits = 0;              ///< simulated: rapids (G0) that meet material
  double sim_most_left_x_mm = 0.0;     ///< simulated: where the most material is left (a finishing's outside the band,
  double sim_most_left_y_mm = 0.0;     ///< another's above its target), part frame [mm]
  double sim_seconds = 0.0;            ///< simulation time [s]
  std::vector<std::filesystem::path> files;  ///< written for this operation
};

/// A part after the last of its simulated operations: what the material model then holds against the design (a
/// finishing's figures) or against that operation's target (a roughing's or a semi-finishing's).
struct PartSummary {
  std::string part;                    ///< "wave_generator", ...
  std::vector<std::string> operations; ///< the simulated operations that cut the model, in order (the first began it)
  std::string begun_from;              ///< what the model began as: "blank" or "design + verify_allowance_mm"
  std::string relative_to;             ///< "design", or "target" (the design + the last operation's stock to leave)
  double stock_to_leave_mm = 0.0;      ///< the last operation's [mm]
  double max_gouge_mm = 0.0;           ///< deepest cut below the design (or below the target by the last cut) [mm]
  double max_scallop_mm = 0.0;         ///< finishing: most material in the reachable band [mm]
  double mean_scallop_mm = 0.0;        ///< finishing: mean material in the band [mm]
  double most_left_mm = 0.0;           ///< most material left: a finishing's outside the band, else above the target [mm]
  double most_left_x_mm = 0.0, most_left_y_mm = 0.0;  ///< where [mm]
  bool ok = true;                      ///< every operation of the chain ok
};

struct RunResult {
  std::vector<OperationSummary> operations;
  std::vector<PartSummary> parts;      ///< every part with a simulated operation, in the order of their first
  nlohmann::json report;               ///< what DIR/report.json holds
  bool ok() const;                     ///< every operation ok
};

struct RunOptions {
  bool verify_all = false;  ///< simulate every operation (helicam verify), not only those with verify = true
  std::string version;      ///< helicam version for the G-code headers
  bool post = true;         ///< write G-code (false: helicam preview)
  bool preview = true;      ///< write DIR/preview.vtm and DIR/preview/ (parts, toolpaths, tools)
  bool png = false;         ///< also render DIR/preview_<operation>.png (drawn on a private Xvfb: no display needed)
  preview::RenderOptions render;  ///< picture size and colouring
  core::Execution execution;      ///< threads (the outputs are the same whatever the count), steps, stop flag
};

/// Runs the job's operations and writes DIR/<operation>.<ext> (G-code for the operation's machine),
/// DIR/<operation>.toolpath.csv, DIR/<operation>.gouge.json and DIR/report.json. Throws core::InvalidInput for an output directory that cannot be written; failed
/// operations are results (ok = false, their gouge report still written), not exceptions.
/// With previews, DIR/preview.vtm and DIR/preview/*.vtp (and PNGs on request). With simulation, also
/// DIR/<operation>.deviation.json and DIR/<operation>.deviation.vti; an operation whose simulated gouge exceeds its gouge
/// tolerance, or whose scallop exceeds its target by more than the simulation's own error, is not ok.
/// Steps are announced through options.execution; when it asks to stop, run_job throws core::Cancelled within a
/// second (the planner, the check and the simulation poll the flag) and publishes nothing. Files an earlier run left
/// in DIR that this run does not make again are removed (report.json lists them under "removed_files"); report.json
/// is moved in last. Throws core::IoError naming the path when a file cannot be published.
RunResult run_job(const Job& job, const std::filesystem::path& out_dir, const RunOptions& options = {});

}  // namespace helicam::job
