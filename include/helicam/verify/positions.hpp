#pragma once
/// \file Tool positions along a planned toolpath, sampled at a given spacing of the ball centre: screws
/// exactly (toolpath::screw_pose), straight moves with the axis on the great circle. Rapid moves are left
/// out (they never cut). The machine program's own interpolation replaces this once it is posted.

#include <vector>

#include "helicam/toolpath/toolpath.hpp"
#include "helicam/verify/simulation.hpp"

namespace helicam::verify {

std::vector<ToolPosition> positions_along(const toolpath::Toolpath& path, double step_mm);

}  // namespace helicam::verify
