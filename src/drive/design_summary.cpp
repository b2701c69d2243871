#include "helicam/drive/design_summary.hpp"

#include <algorithm>
#include <cmath>

namespace helicam::drive {

DesignSummary summarize(const DriveDesign& d, const SummaryOptions& options) {
  DesignSummary s;
  s.design = d;
  s.pitches = pitches(d);
  s.ratios = ratios(d);
  const double mid = 0.5 * (d.R_f_mm + d.R_a_mm);
  for (std::size_t i = 0; const double r : {d.R_f_mm, mid, d.R_a_mm}) s.angle_rows[i++] = {r, flank_angles(d, r)};

  // The product rule through the angles (not the pitches), as a designer would check it.
  const double target = static_cast<double>(d.U) / d.z_E;
  const int n = std::max(options.product_rule_samples, 2);
  for (int i = 0; i < n; ++i) {
    const double r = d.R_f_mm + (d.R_a_mm - d.R_f_mm) * i / (n - 1);
    const FlankAngles a = flank_angles(d, r);
    for (const double product : {std::tan(a.theta1) * std::tan(a.alpha1), std::tan(a.theta2) * std::tan(a.alpha2)}) {
      s.product_rule_max_rel_error = std::max(s.product_rule_max_rel_error, std::abs(product - target) / target);
    }
  }
  s.meshing = simulate_meshing(d, options.meshing);
  s.slot_wall_at_R_f_mm = slot_wall_mm(d, d.R_f_mm);
  s.slot_wall_at_R_a_mm = slot_wall_mm(d, d.R_a_mm);
  s.jam_margin_rad = jam_margin_rad(d);
  s.velocity_jump_mm_per_rad = velocity_jump_mm_per_rad(d);
  return s;
}

}  // namespace helicam::drive
