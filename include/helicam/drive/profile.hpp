#pragma once
/// \file Angular profiles: every working surface of the drive is a right helicoid, so its axial height
/// depends on the angle alone. A profile is that height z(phi) as a chain of linear pieces, one per flank,
/// in the frame of its part. The surfaces, the meshing simulation and the part models all start here.

#include <vector>

#include "helicam/drive/drive_design.hpp"

namespace helicam::drive {

/// Which of a part's two flank families a piece belongs to.
enum class FlankKind {
  Working,  ///< the flank that carries the load (lambda of each period)
  Return,   ///< the non-working, return flank (1 - lambda of each period)
  Land,     ///< a flat land (pitch 0) where a crest is truncated or a root relieved
  Rounding, ///< a facet of a rounded tip (a short helicoid inscribed in the rounding arc)
};

/// One flank along a helix: z(phi) = z_begin + pitch (phi - phi_begin) on [phi_begin, phi_end].
struct ProfileSegment {
  double phi_begin_rad = 0.0;     ///< start angle [rad]
  double phi_end_rad = 0.0;       ///< end angle [rad], > phi_begin
  double z_begin_mm = 0.0;        ///< height at phi_begin [mm]
  double pitch_mm_per_rad = 0.0;  ///< signed helical parameter: > 0 rising with phi, < 0 falling
  FlankKind kind = FlankKind::Working;

  double z_at(double phi_rad) const { return z_begin_mm + pitch_mm_per_rad * (phi_rad - phi_begin_rad); }
  double z_end_mm() const { return z_at(phi_end_rad); }
};

/// Height of a face as a function of angle: contiguous segments with increasing angle.
struct AngularProfile {
  std::vector<ProfileSegment> segments;  ///< contiguous: each segment begins where the previous ends
  double period_rad = 0.0;               ///< > 0: segments cover one period that repeats; 0: not periodic

  double phi_begin_rad() const { return segments.front().phi_begin_rad; }
  double phi_end_rad() const { return segments.back().phi_end_rad; }
  /// Index of the segment holding phi (reduced into the covered period when periodic). Throws
  /// std::out_of_range for a non-periodic profile and phi outside it.
  std::size_t segment_index(double phi_rad) const;
  /// z(phi) [mm], with the same reduction and precondition as segment_index().
  double z_at(double phi_rad) const;
  /// Appends every angle in [a, b] where the slope changes or the profile ends (periodic copies included).
  void breakpoints_in(double a_rad, double b_rad, std::vector<double>& out) const;
};

/// Hand of the end face gear's face in its own frame (z toward the oscillating teeth).
enum class GearHand {
  Standard,  ///< as in the source: the working flank rises with +phi; mates the mirrored front end (sigma = +1)
  Reversed,  ///< mirrored: mates the literal front end (sigma = -1)
};

/// The gear hand that mates a design's tooth front end.
GearHand mating_gear_hand(const DriveDesign& d);

/// Mirror phi -> -phi: a segment [a, b] becomes [-b, -a] with the opposite pitch.
AngularProfile mirrored(const AngularProfile& profile);

/// The profile cut flat at z_max: every part above becomes a land (FlankKind::Land, pitch 0) at z_max.
AngularProfile truncated_above(const AngularProfile& profile, double z_max_mm);
/// The profile cut flat at z_min from below: every part under z_min becomes a land at z_min.
AngularProfile truncated_below(const AngularProfile& profile, double z_min_mm);

/// Wave generator face in the cam frame: root z = 0 at phi = 0, working flank up to the crest z = h at
/// lambda psi_W, return flank down to the next root. Period psi_W.
AngularProfile cam_profile(const DriveDesign& d);
/// End face gear face in the gear frame (z toward the teeth): roots at z = 0, crests at z = h. Period psi_E.
AngularProfile gear_profile(const DriveDesign& d, GearHand hand);
/// Oscillating tooth rear end (meshes with the cam), tooth frame (z toward the gear): vertex z = 0,
/// rising away from it; window [-w/2, w/2] for tooth width w.
AngularProfile tooth_rear_profile(const DriveDesign& d);
/// Oscillating tooth front end (meshes with the gear), tooth frame: vertex z = 0, falling away from it;
/// window [-w/2, w/2]. Its shape follows the design's hand.
AngularProfile tooth_front_profile(const DriveDesign& d);

}  // namespace helicam::drive
