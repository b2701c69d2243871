#pragma once
/// \file The job's tools as the controller side sees them: DIR/tool.tbl (LinuxCNC) and the tool lines of the
/// program headers. T number and pocket from the operations (tool_number), D = 2 R, Z = the tool's overall length
/// from the tip to the holder's top (the gauge line of the tool model) [mm].

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "helicam/job/job_file.hpp"
#include "helicam/post/tool_table.hpp"

namespace helicam::job {

/// Stick-out: the length from the tip to the holder's face (flutes, neck and visible shank) [mm].
double stick_out_mm(const toolpath::Tool& tool);

/// "ball end mill R 3 mm" (or tapered, with its taper angle), "flat end mill R 3 mm", "bull nose end mill R 3 mm,
/// corner r 0.5 mm".
std::string tool_shape(const toolpath::Tool& tool);

/// One entry per T number of the job's operations for which `include(i)` holds (i: index in job.operations;
/// e.g. the LinuxCNC operations whose program was written), in T order.
std::vector<post::ToolTableEntry> tool_table_entries(const Job& job, const std::function<bool(std::size_t)>& include);

/// The operation's tool as its program header names it: T number, name, shape and dimensions, stick-out.
std::string tool_description(const Job& job, const Operation& op);

}  // namespace helicam::job
