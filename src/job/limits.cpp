#include "helicam/job/limits.hpp"

#include <fmt/format.h>

namespace helicam::job {

core::Diagnostic limit_exceeded(const Limits& limits, const std::string& key, const std::string& operation,
                                const std::string& message) {
  const std::size_t value = key == "max_poses"    ? limits.max_poses
                            : key == "max_blocks" ? limits.max_blocks
                                                  : limits.max_gcode_bytes;
  core::Diagnostic d;
  d.file = limits.source;
  d.key = "limits." + key;
  d.value = std::to_string(value);
  const auto line = limits.lines.find(d.key);
  const bool given = line != limits.lines.end();
  if (given) d.line = line->second;
  const char* note = given                   ? ""
                     : limits.source.empty() ? " (the default)"
                                             : " (the default; set it in the job's [limits] table)";
  d.message = fmt::format("operation \"{}\": {}{}", operation, message, note);
  return d;
}

bool exceeds_limits(const core::InvalidInput& error) {
  return !error.diagnostics().empty() && error.diagnostics().front().key.rfind("limits.", 0) == 0;
}

toolpath::PlanResult plan_within(const Limits& limits, const std::string& operation, const surface::PartFaces& part,
                                 const toolpath::Tool& tool, toolpath::PlanOptions options) {
  options.max_poses = limits.max_poses;
  toolpath::PlanResult planned = toolpath::plan_finishing(part, tool, options);
  for (const core::Diagnostic& p : planned.problems) {
    if (!planned.ok && p.key == "max_poses") throw core::InvalidInput({limit_exceeded(limits, p.key, operation, p.message)});
  }
  return planned;
}

}  // namespace helicam::job
