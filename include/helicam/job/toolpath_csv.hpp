#pragma once
/// \file The machine-neutral toolpath file: one CSV row per pose with the move that arrives at it
/// (docs/toolpath-format.md). Part frame, mm, rad.

#include <string>

#include "helicam/toolpath/toolpath.hpp"

namespace helicam::job {

/// The CSV text of a toolpath, a header line first. Doubles are printed round-trip exact.
std::string toolpath_csv(const toolpath::Toolpath& path);

}  // namespace helicam::job
