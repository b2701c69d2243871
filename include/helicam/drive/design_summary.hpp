#pragma once
/// \file Everything a designer checks about a validated design, as plain data: pitches, angles across the
/// flank band, ratios, the constant-ratio product rule, the meshing simulation, slot walls, jam margin.

#include <array>

#include "helicam/drive/drive_design.hpp"
#include "helicam/drive/meshing.hpp"

namespace helicam::drive {

struct SummaryOptions {
  int product_rule_samples = 1001;  ///< radii between R_f and R_a at which the product rule is checked
  MeshingOptions meshing;           ///< the meshing simulation's settings
};

/// Flank angles at one radius.
struct AngleRow {
  double r_mm = 0.0;    ///< radius [mm]
  FlankAngles angles;   ///< [rad]
};

struct DesignSummary {
  DriveDesign design;
  Pitches pitches;                        ///< [mm/rad]
  Ratios ratios;
  std::array<AngleRow, 3> angle_rows{};   ///< at R_f, mid band, R_a
  double product_rule_max_rel_error = 0;  ///< max over r and both flank pairs of |tan(theta) tan(alpha) - U/z_E| / (U/z_E)
  MeshingResult meshing;
  double slot_wall_at_R_f_mm = 0.0;       ///< carrier wall between slots at R_f [mm]
  double slot_wall_at_R_a_mm = 0.0;       ///< at R_a [mm]
  double jam_margin_rad = 0.0;            ///< alpha2(R_f) - atan(mu) [rad]
  double velocity_jump_mm_per_rad = 0.0;  ///< tooth velocity jump at each crest/root per unit cam speed [mm/rad]
};

DesignSummary summarize(const DriveDesign& d, const SummaryOptions& options = {});

}  // namespace helicam::drive
