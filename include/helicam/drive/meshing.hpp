#pragma once
/// \file Rigid meshing simulation: the cam, the z_O oscillating teeth and the gear turned through a full
/// cycle (carrier held). Each tooth's axial position is found twice, from the cam (the lowest position its
/// rear end may take without entering the cam) and from the gear (the highest its front end may take);
/// the difference is the tooth length the drive demands. A consistent design demands a constant length.

#include <optional>

#include "helicam/drive/drive_design.hpp"
#include "helicam/drive/profile.hpp"

namespace helicam::drive {

struct MeshingOptions {
  int steps_per_cam_turn = 3600;         ///< cam positions sampled over one full cam turn relative to the carrier
  std::optional<GearHand> gear_hand;     ///< what-if: mesh with this gear instead of the one that mates the front end
};

struct MeshingResult {
  double max_tooth_length_variation_mm = 0.0;   ///< longest minus shortest tooth length demanded over all teeth and
                                                ///< positions [mm]; 0 up to rounding for a consistent design
  double mean_teeth_on_working_flank = 0.0;     ///< teeth whose rear end rests on a cam working flank, time average
  int worst_tooth = 0;                          ///< tooth index whose demanded length deviates most from the mean
  double worst_cam_angle_rad = 0.0;             ///< cam angle (relative to the carrier) at that deviation [rad]
  int steps = 0;                                ///< cam positions simulated
};

/// Runs the simulation. The gear turns by the Willis relation of the gear's hand; the tooth profiles
/// come from the design. Exact up to rounding: contact heights are evaluated at every breakpoint.
MeshingResult simulate_meshing(const DriveDesign& d, const MeshingOptions& options = {});

}  // namespace helicam::drive
