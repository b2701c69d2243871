#pragma once
/// \file Tool-axis policies: how the unit tool axis of each pose is chosen. A ball end mill cuts the same
/// surface whatever its axis (the CL point is the ball centre), so the axis only decides where the neck,
/// shank and holder go. Every base policy is screw-invariant (constant in a frame that screws with the
/// part), so a helix pass stays one exact screw move whichever is used. Part frame, radians.

#include <functional>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "helicam/surface/part_faces.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::toolpath {

/// The part axis (+z for a face whose material lies below, -z otherwise): 4-axis machining.
struct FixedAxis {};

/// Relative to the contact normal n and the feed direction f (projected normal to n), b = n x f:
/// axis = cos(tilt) (cos(lead) n + sin(lead) f) + sin(tilt) b.
struct LeadTilt {
  double lead_rad = 0.0;  ///< lean toward the feed direction [rad], in (-pi/2, pi/2)
  double tilt_rad = 0.0;  ///< sideways lean toward b = n x f [rad], in (-pi/2, pi/2)
};

/// The bisector of the groove (root V) the contact flank runs into: normalize(n_left + n_right) at the
/// root line and the contact radius, carried round the axis to the contact angle. For the gear it leans
/// (alpha1 - alpha2)/2 from the part axis, away from the steep flank.
struct GrooveBisector {};

using BaseAxisPolicy = std::variant<FixedAxis, LeadTilt, GrooveBisector>;

/// Clearance of the tool (neck, shank, holder) at a pose [mm]: > 0 clear, < 0 colliding. Supplied by the
/// collision module; the planner never computes it itself.
using ClearanceFunction = std::function<double(const Pose&)>;

/// Starts from a base policy and, where the clearance is below the requirement, searches tilts of the
/// axis away from it (rings of growing tilt, azimuths round each ring) for the smallest tilt that clears.
struct ClearanceSearch {
  BaseAxisPolicy base = GrooveBisector{};  ///< axis tried first
  ClearanceFunction clearance;             ///< required; see ClearanceFunction
  double required_clearance_mm = 0.1;      ///< clearance to reach [mm]
  double max_tilt_rad = 0.6;               ///< largest tilt away from the base axis [rad], > 0
  int tilt_rings = 12;                     ///< tilt rings between 0 and max_tilt_rad, >= 1
  int azimuths = 16;                       ///< azimuths per ring, >= 3
};

using ToolAxisPolicy = std::variant<FixedAxis, LeadTilt, GrooveBisector, ClearanceSearch>;

/// Smoothing along a pass and the bound on the axis change per move.
struct AxisSmoothing {
  double max_step_rad = 0.05;  ///< largest axis change over one move [rad], > 0; screws and pivots are subdivided to meet it
  int iterations = 0;          ///< Laplacian smoothing sweeps over poses not fixed by screws; 0: none
  double weight = 0.5;         ///< smoothing weight per sweep, in (0, 1]
};

/// Signed lean of the groove bisector of the root next to `flank` from the part axis at contact radius r,
/// positive toward +phi [rad]. For the gear: (alpha1 - alpha2)/2 in magnitude.
double groove_lean_rad(const surface::PartFaces& part, int flank, double r_mm);

/// The axis of a base policy at a pose with unit feed direction feed (part frame).
Eigen::Vector3d base_axis(const surface::PartFaces& part, const Pose& pose, const Eigen::Vector3d& feed,
                          const BaseAxisPolicy& policy);

/// Outcome of choosing an axis at one pose.
struct AxisChoice {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  bool met = true;          ///< the policy's goal (clearance) is met
  double clearance_mm = 0;  ///< clearance at the chosen axis (ClearanceSearch only)
};

/// The axis of any policy at a pose. When the pose starts a screw, ClearanceSearch probes the clearance at
/// the screw's start, middle and end with the candidate axis screwed along, so one axis serves the screw.
AxisChoice choose_axis(const surface::PartFaces& part, const Pose& pose, const Eigen::Vector3d& feed,
                       const ToolAxisPolicy& policy, const ScrewMove* screw = nullptr);

/// Unit feed direction at pose i of a chain (the direction of the move leaving it, or arriving at the last).
Eigen::Vector3d feed_direction(const std::vector<Pose>& poses, const std::vector<Move>& moves, std::size_t i);

/// Sets the axis of every pose of a chain by the policy. A screw's end pose gets the screwed start axis,
/// so the screw stays exact. Returns the number of poses where the policy's goal was not met (flagged).
int assign_axes(const surface::PartFaces& part, std::vector<Pose>& poses, const std::vector<Move>& moves,
                const ToolAxisPolicy& policy);

/// Laplacian smoothing of the axes of a chain; poses at either end of a screw stay fixed.
void smooth_axes(std::vector<Pose>& poses, const std::vector<Move>& moves, const AxisSmoothing& smoothing);

/// Angle between the axes at the two ends of every move, the largest [rad].
double max_axis_step_rad(const std::vector<Pose>& poses, const std::vector<Move>& moves);

}  // namespace helicam::toolpath
