#pragma once
/// \file The drive design: the parameters of an asymmetric end face harmonic drive, their validation,
/// and the quantities derived from them in closed form (pitches, flank angles, ratios, slot walls,
/// jam margin). Lengths in mm, angles in radians. See docs/MATH.md for every formula.

#include <optional>
#include <vector>

#include "helicam/core/error.hpp"

namespace helicam::drive {

/// Hand of the oscillating tooth's front end (the end that meshes with the end face gear).
enum class FrontHand {
  Mirrored,  ///< the consistent form of MATH.md: the source's front end mirrored; gear as in the source; z_O = z_E - U
  Literal,   ///< the source's front end as printed; the gear hand must be reversed and z_O = z_E + U (narrow teeth)
};

/// A design as the user states it. Required fields are optional here only so that a missing one can be
/// reported with the others; fields with a default take it when left empty.
struct DesignSpec {
  std::optional<int> U;                        ///< waves on the wave generator (face cam), >= 1; required
  std::optional<int> z_E;                      ///< teeth on the end face gear, > U; required
  std::optional<int> z_O;                      ///< oscillating teeth; default: the count the hand needs (z_E - U mirrored, z_E + U literal)
  std::optional<double> lambda;                ///< asymmetry coefficient, 0 < lambda < 1; required
  std::optional<double> h_mm;                  ///< cam lift = gear tooth height [mm], > 0; required
  std::optional<double> R_f_mm;                ///< inner radius of the flank band [mm], > 0; required
  std::optional<double> R_a_mm;                ///< outer radius of the flank band [mm], > R_f; required
  FrontHand hand = FrontHand::Mirrored;        ///< hand of the tooth front end
  std::optional<double> tooth_width_rad;       ///< angular tooth width [rad]; default: the full 2*pi/z_E where it fits the slot
  double friction_coefficient = 0.1;           ///< tooth/slot and tooth/flank friction coefficient, for the jam margin
};

/// A validated design; every field is set and consistent. Build one with make_design().
struct DriveDesign {
  int U = 0;                          ///< waves on the wave generator
  int z_E = 0;                        ///< teeth on the end face gear
  int z_O = 0;                        ///< oscillating teeth (slots in the carrier)
  double lambda = 0.5;                ///< asymmetry coefficient
  double h_mm = 0.0;                  ///< cam lift = gear tooth height [mm]
  double R_f_mm = 0.0;                ///< inner radius of the flank band [mm]
  double R_a_mm = 0.0;                ///< outer radius of the flank band [mm]
  FrontHand hand = FrontHand::Mirrored;  ///< hand of the tooth front end
  int sigma = +1;                     ///< Willis sign: +1 for z_O | z_E - U, -1 for z_O | z_E + U
  double tooth_width_rad = 0.0;       ///< angular width of an oscillating tooth [rad]
  double friction_coefficient = 0.1;  ///< friction coefficient used for the jam margin
};

/// Helical parameters p [mm/rad] of the four flank families (all positive).
struct Pitches {
  double W1 = 0.0;  ///< cam working flank, hU/(2 pi lambda)
  double W2 = 0.0;  ///< cam return flank, hU/(2 pi (1 - lambda))
  double E1 = 0.0;  ///< gear working flank, h z_E/(2 pi lambda)
  double E2 = 0.0;  ///< gear return flank, h z_E/(2 pi (1 - lambda))
};

/// Flank angles at one radius [rad]: cam lead angles from the circumferential direction, gear flank
/// angles from the axis.
struct FlankAngles {
  double theta1 = 0.0;  ///< cam working flank lead angle, tan = p_W1 / r
  double theta2 = 0.0;  ///< cam return flank lead angle, tan = p_W2 / r
  double alpha1 = 0.0;  ///< gear working flank angle, tan = r / p_E1
  double alpha2 = 0.0;  ///< gear return flank angle, tan = r / p_E2
};

/// Transmission ratios (input speed / output speed) with one member held.
struct Ratios {
  double carrier_fixed = 0.0;  ///< i_WE = sigma z_E / U
  double gear_fixed = 0.0;     ///< i_WH = 1 - sigma z_E / U
  double cam_fixed = 0.0;      ///< i_HE = z_E / (z_E - sigma U)
};

/// The design a spec describes, or every problem that keeps it from being one.
struct DesignResult {
  std::optional<DriveDesign> design;          ///< set when problems is empty
  std::vector<core::Diagnostic> problems;     ///< key = the spec field's job-file key (e.g. "lambda"), no file;
                                              ///< a missing required field has an empty value and a message starting "missing"
};

/// Applies the defaults, checks every rule (ranges, hand and tooth count against the rigid meshing
/// simulation, tooth width against the slot pitch, return-stroke jam) and reports all problems at once.
DesignResult make_design(const DesignSpec& spec);

/// The consistent oscillating tooth count for a hand: z_E - U (mirrored) or z_E + U (literal).
int consistent_tooth_count(int U, int z_E, FrontHand hand);

double wave_period_rad(const DriveDesign& d);   ///< psi_W = 2 pi / U
double tooth_period_rad(const DriveDesign& d);  ///< psi_E = psi_O = 2 pi / z_E
double slot_pitch_rad(const DriveDesign& d);    ///< 2 pi / z_O

Pitches pitches(const DriveDesign& d);
FlankAngles flank_angles(const DriveDesign& d, double r_mm);
Ratios ratios(const DriveDesign& d);

/// Carrier wall between two neighbouring slots at radius r [mm]: r (2 pi / z_O - tooth width).
double slot_wall_mm(const DriveDesign& d, double r_mm);
/// alpha2(R_f) minus the friction angle atan(mu) [rad]; the return stroke jams when it is <= 0.
double jam_margin_rad(const DriveDesign& d);
/// Jump of the tooth's axial velocity at each crest/root passage per unit cam speed [mm/rad]: p_W1 + p_W2.
double velocity_jump_mm_per_rad(const DriveDesign& d);

}  // namespace helicam::drive
