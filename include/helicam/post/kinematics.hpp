#pragma once
/// \file Forward and inverse kinematics of a machine's rotary chain (table-table up to two rotaries): joints
/// to tool tip and axis in the part frame and back, both IK branches, choice by continuity, limits and a
/// preference, singularity handling (tool axis along the part-carrying rotary: hold it), unwinding.

#include <array>
#include <string>
#include <vector>

#include "helicam/post/machine.hpp"
#include "helicam/post/moves.hpp"

namespace helicam::post {

/// Joint positions: linear axes in the program frame [mm] and the rotary chain in order [rad].
struct Joints {
  Eigen::Vector3d xyz_mm = Eigen::Vector3d::Zero();
  std::array<double, 2> rotary_rad{0.0, 0.0};  ///< only the first machine.rotary.size() are used
};

enum class BranchPreference {
  Nearest,          ///< the branch closest to the previous joints (first pose: the smaller |first rotary|)
  PrimaryPositive,  ///< first rotary of the chain >= 0 where reachable, else the other branch
  PrimaryNegative,  ///< first rotary <= 0 where reachable, else the other branch
};

struct IkOptions {
  BranchPreference preference = BranchPreference::Nearest;  ///< branch choice
  /// Tool axis within this angle of the innermost rotary's axis counts as singular: that rotary holds its
  /// hint value and the outer rotary takes the small tilt [rad].
  double singular_tilt_rad = 1e-9;
  /// Largest accepted angle between the requested and the reachable tool axis (4-axis machines) [rad].
  double axis_tolerance_rad = 1e-9;
};

/// Tool tip and axis in the part frame for the joints. tool_length_mm matters for ToolLength::Post only.
ToolPose forward(const Machine& machine, const Joints& joints, double tool_length_mm = 0.0);
/// Tool axis in the part frame for the rotary angles alone.
Eigen::Vector3d forward_axis(const Machine& machine, const std::array<double, 2>& rotary_rad);

/// Linear joints that put the tip at `tip_mm` (part frame) for the given rotary angles.
Eigen::Vector3d linear_joints(const Machine& machine, const std::array<double, 2>& rotary_rad,
                              const Eigen::Vector3d& tip_mm, double tool_length_mm = 0.0);

/// Both IK branches (one when singular or with fewer than two rotaries), each rotary unwound to the
/// value nearest `hint`, limits not checked. Empty when the axis cannot be reached (4-axis: tilted axis).
std::vector<Joints> inverse_all(const Machine& machine, const ToolPose& pose, const Joints& hint,
                                const IkOptions& options = {}, double tool_length_mm = 0.0);

/// Whether the joints are inside every axis limit; otherwise `why` says which axis and limit.
bool within_limits(const Machine& machine, const Joints& joints, std::string* why = nullptr);

/// The chosen IK solution: within limits, nearest the hint (continuity) after the preference; rotaries
/// unwound (no 360 deg jumps; wrapping axes too, since the controller moves them the short way).
/// Throws core::InvalidInput naming the pose index, the machine file and the violated axis key when no
/// branch is reachable within limits (never clamped), or when a 4-axis machine is asked for a tilted axis.
Joints inverse(const Machine& machine, const ToolPose& pose, const Joints& hint, int pose_index,
               const IkOptions& options = {}, double tool_length_mm = 0.0);

/// For a screw about the part z axis: the index of the rotary whose line is the part z axis at these
/// joints and the rate d(joint)/d(screw angle), so the screw is that rotary alone plus a straight line of
/// the linear joints. Returns -1 when no rotary carries the part axis.
int screw_rotary(const Machine& machine, const Joints& joints, double& rate);

}  // namespace helicam::post
