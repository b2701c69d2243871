#include <cstdio>

#include <fmt/format.h>

#include "commands.hpp"
#include "set_option.hpp"
#include "helicam/core/units.hpp"
#include "helicam/drive/design_summary.hpp"
#include "helicam/job/job_file.hpp"
#include "helicam/job/report_json.hpp"

namespace helicam::cli {

using core::rad_to_deg;

CLI::App* add_design_command(CLI::App& app, DesignOptions& options) {
  CLI::App* cmd = app.add_subcommand("design", "Validate a job's drive design and report its geometry");
  cmd->add_option("job", options.job_file, "Job file (TOML) with a [design] table")->required();
  add_set_option(cmd, options.set);
  cmd->add_flag("--json", options.json, "Print the report as one JSON object on stdout");
  return cmd;
}

namespace {

std::string table(const drive::DesignSummary& s, const std::string& source) {
  const drive::DriveDesign& d = s.design;
  std::string out;
  auto line = [&out](std::string text) { out += text + '\n'; };
  line(fmt::format("design of {}", source));
  line(fmt::format("  U = {}, z_E = {}, z_O = {}, lambda = {}, h = {} mm, R_f-R_a = {}-{} mm", d.U, d.z_E, d.z_O,
                   d.lambda, d.h_mm, d.R_f_mm, d.R_a_mm));
  line(fmt::format("  front end hand: {} (sigma = {:+d}), tooth width {:.4f} deg, friction coefficient {}",
                   d.hand == drive::FrontHand::Mirrored ? "mirrored" : "literal", d.sigma, rad_to_deg(d.tooth_width_rad),
                   d.friction_coefficient));
  line("");
  line(fmt::format("  pitches [mm/rad]   p_W1 {:.4f}  p_W2 {:.4f}  p_E1 {:.4f}  p_E2 {:.4f}", s.pitches.W1, s.pitches.W2,
                   s.pitches.E1, s.pitches.E2));
  line(fmt::format("  ratios             carrier fixed i_WE {:+.5g}  gear fixed i_WH {:+.5g}  cam fixed i_HE {:+.6g}",
                   s.ratios.carrier_fixed, s.ratios.gear_fixed, s.ratios.cam_fixed));
  line("");
  line("  r [mm]   theta1   theta2   alpha1   alpha2   [deg]");
  for (const auto& row : s.angle_rows) {
    line(fmt::format("  {:6.2f}  {:7.3f}  {:7.3f}  {:7.3f}  {:7.3f}", row.r_mm, rad_to_deg(row.angles.theta1),
                     rad_to_deg(row.angles.theta2), rad_to_deg(row.angles.alpha1), rad_to_deg(row.angles.alpha2)));
  }
  line("");
  line(fmt::format("  product rule tan(theta) tan(alpha) = U/z_E: max relative error {:.3g}", s.product_rule_max_rel_error));
  line(fmt::format("  meshing simulation ({} cam positions): tooth length variation {:.3g} mm, "
                   "mean teeth on working flank {:.3f} of {}",
                   s.meshing.steps, s.meshing.max_tooth_length_variation_mm, s.meshing.mean_teeth_on_working_flank, d.z_O));
  line(fmt::format("  slot wall: {:.4f} mm at R_f, {:.4f} mm at R_a", s.slot_wall_at_R_f_mm, s.slot_wall_at_R_a_mm));
  line(fmt::format("  return-stroke jam margin alpha2(R_f) - atan(mu): {:.3f} deg", rad_to_deg(s.jam_margin_rad)));
  line(fmt::format("  velocity jump at crest/root: {:.4f} mm/rad of cam rotation", s.velocity_jump_mm_per_rad));
  return out;
}

}  // namespace

int run_design(const DesignOptions& options) {
  const job::Job job = job::read_job_file(options.job_file, set_overrides(options.set));
  const drive::DesignSummary summary = drive::summarize(job.design);
  const std::string text = options.json ? job::to_json(summary).dump(2) + "\n" : table(summary, job.source);
  std::fwrite(text.data(), 1, text.size(), stdout);
  return 0;
}

}  // namespace helicam::cli
