#pragma once
/// \file Tool positions to simulate, sampled at a given spacing of the ball centre: along a planned toolpath
/// (screws exact, straight moves with the axis on the great circle), or — what the machine really does — along
/// a posted machine program, its joints interpolated between block ends the way the controller interpolates
/// them and pushed through the machine's forward kinematics.

#include <cstddef>
#include <vector>

#include "helicam/post/machine.hpp"
#include "helicam/core/unbounded.hpp"
#include "helicam/post/program.hpp"
#include "helicam/toolpath/toolpath.hpp"
#include "helicam/verify/simulation.hpp"

namespace helicam::verify {

std::vector<ToolPosition> positions_along(const toolpath::Toolpath& path, double step_mm);

/// A rapid block of a machine program, sampled like the feeds: where it runs among the cutting positions.
struct RapidMotion {
  std::size_t after = 0;                  ///< cutting positions (ProgramMotion::positions) before it, in program order
  std::size_t block = 0;                  ///< its index among the program's motion blocks (from 0)
  std::vector<ToolPosition> positions;    ///< the CL points along it, its end included
};

/// A machine program's motion as positions to simulate: the feed blocks' (which cut) and the rapids' (which must
/// meet no material), both in program order.
struct ProgramMotion {
  std::vector<ToolPosition> positions;  ///< along the feed blocks (G1, G2, G3)
  std::vector<RapidMotion> rapids;      ///< along the rapid blocks (G0)
};

/// Tool positions along a machine program's motion blocks (CL point = FK tip + h axis, h the CL point's height above
/// the tip: toolpath::corner_radius_of), every block sampled at most step_mm apart and with the tip's height changing
/// by at most rise_mm between samples (a flat bottom's staircase; both measured on a first sampling). A rapid is
/// interpolated as the controller runs a G0 of LinuxCNC: its joints together, on a straight line in joint space. The
/// first block (from wherever the machine stands) contributes its end alone.
/// `tool_length_mm` is the one the program was posted with (machines with tool_length = "post"). Runs on
/// execution.threads (the same positions whatever their count); polls execution.stop at every block (throws
/// core::Cancelled).
ProgramMotion positions_along(const post::MachineProgram& program, const post::Machine& machine, double cl_height_mm,
                              double step_mm, double tool_length_mm = 0.0, const core::Execution& execution = {},
                              double rise_mm = core::unbounded);

}  // namespace helicam::verify
