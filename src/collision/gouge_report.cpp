#include "helicam/collision/gouge_report.hpp"

#include <fmt/format.h>

namespace helicam::collision {

const GougeEvent* GougeReport::worst() const {
  if (worst_gouge) return &*worst_gouge;
  if (worst_collision) return &*worst_collision;
  return nullptr;
}

std::size_t GougeReport::gouge_count() const {
  std::size_t n = 0;
  for (const GougeEvent& e : events) n += e.kind == EventKind::Gouge ? 1 : 0;
  return n;
}

std::size_t GougeReport::collision_count() const { return events.size() - gouge_count(); }

std::string body_name(toolpath::ToolPart part) {
  switch (part) {
    case toolpath::ToolPart::End: return "end";
    case toolpath::ToolPart::Flute: return "flute";
    case toolpath::ToolPart::Neck: return "neck";
    case toolpath::ToolPart::Shank: return "shank";
    case toolpath::ToolPart::Holder: return "holder";
  }
  return "body";
}

std::string face_name(const mesh::FaceRef& face) {
  switch (face.kind) {
    case mesh::FaceKind::Flank: return fmt::format("flank {}", face.flank);
    case mesh::FaceKind::LowerPlane: return "lower plane";
    case mesh::FaceKind::UpperPlane: return "upper plane";
    case mesh::FaceKind::InnerCylinder: return "inner cylinder";
    case mesh::FaceKind::OuterCylinder: return "outer cylinder";
    case mesh::FaceKind::SideStart: return "start side plane";
    case mesh::FaceKind::SideEnd: return "end side plane";
  }
  return "face";
}

std::string describe(const GougeEvent& e) {
  std::string body = e.body == toolpath::ToolPart::End ? "tool end" : body_name(e.body);
  if (e.body == toolpath::ToolPart::Holder && e.holder_index >= 0) body += fmt::format(" piece {}", e.holder_index);
  const std::string where = e.on_move ? fmt::format("on move {} at {:.3f}", e.pose, e.move_parameter)
                                      : fmt::format("at pose {}", e.pose);
  const std::string target = e.obstacle.empty() ? face_name(e.face) : fmt::format("obstacle '{}'", e.obstacle);
  const std::string at = fmt::format("({:.6f}, {:.6f}, {:.6f}) mm", e.location_mm.x(), e.location_mm.y(), e.location_mm.z());
  if (e.kind == EventKind::Gouge) {
    return fmt::format("gouge: {} {} is {:.4f} um inside {} at {}", body, where, e.depth_mm * 1e3, target, at);
  }
  if (e.depth_mm > 0.0) {
    return fmt::format("collision: {} {} is {:.4f} um inside {} at {} (clearance {:.4f} mm required)", body, where,
                       e.depth_mm * 1e3, target, at, e.required_clearance_mm);
  }
  return fmt::format("collision: {} {} clears {} by {:.4f} mm at {}, {:.4f} mm required", body, where, target,
                     -e.depth_mm, at, e.required_clearance_mm);
}

}  // namespace helicam::collision
