#include "helicam/collision/tool_body.hpp"

#include <algorithm>
#include <cmath>

namespace helicam::collision {

std::vector<BodyPiece> body_pieces(const toolpath::Tool& tool, double cone_step_mm, double end_reach_mm) {
  std::vector<BodyPiece> out;
  double end_top_radius = tool.radius_mm;
  for (const toolpath::ToolSection& s : toolpath::envelope(tool)) {
    if (s.part == toolpath::ToolPart::End) {  // checked exactly: a ball by its centre, a flat or bull end by the drop
      end_top_radius = s.r_end_mm;
      continue;
    }
    if (!(s.z_end_mm > s.z_begin_mm)) continue;
    const double dr = std::abs(s.r_end_mm - s.r_begin_mm);
    const int n = (cone_step_mm > 0.0 && dr > cone_step_mm) ? static_cast<int>(std::ceil(dr / cone_step_mm)) : 1;
    for (int k = 0; k < n; ++k) {
      const double f0 = static_cast<double>(k) / n;
      const double f1 = static_cast<double>(k + 1) / n;
      BodyPiece p;
      p.part = s.part;
      p.holder_index = s.holder_index;
      p.z_begin_mm = s.z_begin_mm + f0 * (s.z_end_mm - s.z_begin_mm);
      p.z_end_mm = s.z_begin_mm + f1 * (s.z_end_mm - s.z_begin_mm);
      const double r0 = s.r_begin_mm + f0 * (s.r_end_mm - s.r_begin_mm);
      const double r1 = s.r_begin_mm + f1 * (s.r_end_mm - s.r_begin_mm);
      p.radius_mm = std::max(r0, r1);
      p.cutting = s.part == toolpath::ToolPart::Flute;
      out.push_back(p);
    }
  }
  constexpr double kSlack = 1e-12;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double below = i == 0 ? end_top_radius : out[i - 1].radius_mm;
    const double above = i + 1 < out.size() ? out[i + 1].radius_mm : 0.0;
    out[i].extend_below_mm = out[i].radius_mm > below + kSlack ? end_reach_mm : 0.0;
    out[i].extend_above_mm = out[i].radius_mm > above + kSlack ? end_reach_mm : 0.0;
  }
  return out;
}

}  // namespace helicam::collision
