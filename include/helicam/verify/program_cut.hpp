#pragma once
/// \file A machine program's cut of the material model, in program order, with the check that its rapids meet no
/// material: a G0 through stock that is still there is a crash, whatever the planner assumed about the stock.
/// Material only ever goes, so a rapid clear of the model before the program is clear at its own time too; only the
/// rapids that are not are checked again against the model as the feeds before them left it. Part frame, mm.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "helicam/core/execution.hpp"
#include "helicam/toolpath/tool.hpp"
#include "helicam/verify/positions.hpp"
#include "helicam/verify/simulation.hpp"

namespace helicam::verify {

/// A rapid that meets material.
struct RapidHit {
  std::size_t block = 0;                                 ///< index of the rapid among the program's motion blocks
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();   ///< the CL point where it meets the most material
  double depth_mm = 0.0;                                 ///< the deepest material it meets at one cell [mm]
};

/// What a program's cut did.
struct ProgramCut {
  CutStats stats;                   ///< of the feeds (summed over the stretches between checked rapids)
  std::vector<RapidHit> rapid_hits; ///< the rapids meeting more than the allowed depth, in program order
  std::size_t rapids_checked_in_order = 0;  ///< rapids the model before the program did not clear
};

/// Cuts `stock` with the program's feeds (cut) and checks every rapid against the material present when it runs:
/// a rapid meeting more than `rapid_depth_mm` of it is a hit. Rapids clear of the stock before the first feed need no
/// more; when some are not, the feeds are cut in stretches up to each of them (the result is the same: the cut is a
/// minimum) and those are measured in turn. Throws as cut.
ProgramCut cut_program(HeightField& stock, const toolpath::Tool& tool, ProgramMotion motion,
                       const SimulationOptions& options, double rapid_depth_mm, const core::Execution& execution = {});

}  // namespace helicam::verify
