#pragma once
// Designs the tests build from: the reference designs D1 and D2 of docs/MATH.md and variations.

#include <stdexcept>

#include "helicam/core/error.hpp"
#include "helicam/drive/drive_design.hpp"

namespace helicam::test {

inline drive::DesignSpec spec(int U, int z_E, double lambda, double h_mm = 6.0, double R_f_mm = 30.0,
                              double R_a_mm = 45.0) {
  drive::DesignSpec s;
  s.U = U;
  s.z_E = z_E;
  s.lambda = lambda;
  s.h_mm = h_mm;
  s.R_f_mm = R_f_mm;
  s.R_a_mm = R_a_mm;
  return s;
}

/// The spec without friction: geometry sweeps reach lambda where a real drive's return stroke would jam.
inline drive::DesignSpec frictionless(drive::DesignSpec s) {
  s.friction_coefficient = 0.0;
  return s;
}

/// The design of a spec that must be valid.
inline drive::DriveDesign design(const drive::DesignSpec& s) {
  drive::DesignResult r = drive::make_design(s);
  if (!r.design) throw core::InvalidInput(r.problems);
  return *r.design;
}

inline drive::DriveDesign d1() { return design(spec(2, 40, 0.5)); }
inline drive::DriveDesign d2() { return design(spec(2, 40, 0.7)); }

/// D2 in the other consistent form of MATH.md: literal front end, reversed gear hand, z_O = z_E + U = 42,
/// narrow teeth (8 deg of the 8.57 deg slot pitch).
inline drive::DriveDesign d2_literal() {
  drive::DesignSpec s = spec(2, 40, 0.7);
  s.hand = drive::FrontHand::Literal;
  s.tooth_width_rad = 8.0 * 3.14159265358979323846 / 180.0;
  return design(s);
}

}  // namespace helicam::test
