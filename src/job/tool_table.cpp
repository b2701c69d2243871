#include "helicam/job/tool_table.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "helicam/core/units.hpp"

namespace helicam::job {

double stick_out_mm(const toolpath::Tool& t) { return t.flute_length_mm + t.neck_length_mm + t.shank_length_mm; }

std::string tool_shape(const toolpath::Tool& t) {
  switch (t.shape) {
    case toolpath::ToolShape::Flat: return fmt::format("flat end mill R {} mm", t.radius_mm);
    case toolpath::ToolShape::Bull:
      return fmt::format("bull nose end mill R {} mm, corner r {} mm", t.radius_mm, t.corner_radius_mm);
    case toolpath::ToolShape::Ball: break;
  }
  return t.taper_angle_rad > 0.0
             ? fmt::format("tapered ball end mill R {} mm, taper {} deg", t.radius_mm, core::rad_to_deg(t.taper_angle_rad))
             : fmt::format("ball end mill R {} mm", t.radius_mm);
}

std::vector<post::ToolTableEntry> tool_table_entries(const Job& job, const std::function<bool(std::size_t)>& include) {
  std::vector<post::ToolTableEntry> entries;
  std::set<int> seen;
  for (std::size_t i = 0; i < job.operations.size(); ++i) {
    const Operation& op = job.operations[i];
    if (!include(i)) continue;
    if (!seen.insert(op.tool_number).second) continue;  // the job file gives one tool per T number
    const toolpath::Tool& t = job.tool_of(op);
    entries.push_back({op.tool_number, 2.0 * t.radius_mm, toolpath::overall_length_mm(t), op.tool + " " + tool_shape(t)});
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.number < b.number; });
  return entries;
}

std::string tool_description(const Job& job, const Operation& op) {
  const toolpath::Tool& t = job.tool_of(op);
  return fmt::format("T{} {}: {}, flutes {} mm, neck R {} x {} mm, shank R {} x {} mm, stick-out {} mm, overall {} mm",
                     op.tool_number, op.tool, tool_shape(t), t.flute_length_mm, t.neck_radius_mm, t.neck_length_mm,
                     t.shank_radius_mm, t.shank_length_mm, stick_out_mm(t), toolpath::overall_length_mm(t));
}

}  // namespace helicam::job
