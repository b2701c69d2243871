#include "helicam/job/report_json.hpp"

#include "helicam/core/units.hpp"

namespace helicam::job {

using core::rad_to_deg;

nlohmann::json to_json(const drive::DesignSummary& s) {
  const drive::DriveDesign& d = s.design;
  nlohmann::json angles = nlohmann::json::array();
  for (const auto& row : s.angle_rows) {
    angles.push_back({{"r_mm", row.r_mm},
                      {"theta1", rad_to_deg(row.angles.theta1)},
                      {"theta2", rad_to_deg(row.angles.theta2)},
                      {"alpha1", rad_to_deg(row.angles.alpha1)},
                      {"alpha2", rad_to_deg(row.angles.alpha2)}});
  }
  return {
      {"U", d.U},
      {"z_E", d.z_E},
      {"z_O", d.z_O},
      {"lambda", d.lambda},
      {"h_mm", d.h_mm},
      {"R_f_mm", d.R_f_mm},
      {"R_a_mm", d.R_a_mm},
      {"hand", d.hand == drive::FrontHand::Mirrored ? "mirrored" : "literal"},
      {"sigma", d.sigma},
      {"tooth_width_deg", rad_to_deg(d.tooth_width_rad)},
      {"friction_coefficient", d.friction_coefficient},
      {"pitches_mm_per_rad", {{"W1", s.pitches.W1}, {"W2", s.pitches.W2}, {"E1", s.pitches.E1}, {"E2", s.pitches.E2}}},
      {"ratios",
       {{"carrier_fixed", s.ratios.carrier_fixed}, {"gear_fixed", s.ratios.gear_fixed}, {"cam_fixed", s.ratios.cam_fixed}}},
      {"angles_deg", angles},
      {"product_rule_max_rel_error", s.product_rule_max_rel_error},
      {"meshing",
       {{"max_tooth_length_variation_mm", s.meshing.max_tooth_length_variation_mm},
        {"mean_teeth_on_working_flank", s.meshing.mean_teeth_on_working_flank},
        {"steps", s.meshing.steps}}},
      {"slot_wall_mm", {{"R_f", s.slot_wall_at_R_f_mm}, {"R_a", s.slot_wall_at_R_a_mm}}},
      {"jam_margin_deg", rad_to_deg(s.jam_margin_rad)},
      {"velocity_jump_mm_per_rad", s.velocity_jump_mm_per_rad},
  };
}

}  // namespace helicam::job
