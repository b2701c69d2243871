#pragma once
/// \file The design the benchmarks run on: D2 of docs/MATH.md (U 2, z_E 40, lambda 0.7, h 6, R_f 30, R_a 45 mm).

#include "helicam/drive/drive_design.hpp"

namespace helicam::bench {

/// D2, or D2 with another tooth count (z_O follows: z_E - U) and no friction (at z_E = 160 D2's return flank is too
/// steep for the default friction coefficient: the drive would jam, but its geometry is what the benchmarks plan).
inline drive::DriveDesign d2(int z_E = 40) {
  drive::DesignSpec s;
  s.U = 2;
  s.z_E = z_E;
  s.lambda = 0.7;
  s.h_mm = 6.0;
  s.R_f_mm = 30.0;
  s.R_a_mm = 45.0;
  if (z_E != 40) s.friction_coefficient = 0.0;
  return drive::make_design(s).design.value();
}

}  // namespace helicam::bench
