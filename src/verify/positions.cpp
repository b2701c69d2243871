#include "helicam/verify/positions.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace helicam::verify {

std::vector<ToolPosition> positions_along(const toolpath::Toolpath& path, double step_mm) {
  std::vector<ToolPosition> out;
  if (path.poses.empty()) return out;
  out.push_back({path.poses.front().center_mm, path.poses.front().axis});
  for (std::size_t i = 0; i + 1 < path.poses.size(); ++i) {
    const toolpath::Pose& a = path.poses[i];
    const toolpath::Pose& b = path.poses[i + 1];
    if (b.feed == toolpath::FeedKind::Rapid) {
      out.push_back({b.center_mm, b.axis});
      continue;
    }
    if (const auto* screw = std::get_if<toolpath::ScrewMove>(&path.moves[i])) {
      const double rho = std::hypot(a.center_mm.x(), a.center_mm.y());
      const double length = std::abs(screw->angle_rad) * std::hypot(rho, screw->pitch_mm_per_rad);
      const int n = std::max(1, static_cast<int>(std::ceil(length / step_mm)));
      for (int k = 1; k <= n; ++k) {
        const toolpath::Pose p = toolpath::screw_pose(a, *screw, screw->angle_rad * k / n);
        out.push_back({p.center_mm, p.axis});
      }
    } else {
      const int n = std::max(1, static_cast<int>(std::ceil((b.center_mm - a.center_mm).norm() / step_mm)));
      for (int k = 1; k <= n; ++k) {
        const double t = static_cast<double>(k) / n;
        out.push_back({(1.0 - t) * a.center_mm + t * b.center_mm, ((1.0 - t) * a.axis + t * b.axis).normalized()});
      }
    }
  }
  return out;
}

}  // namespace helicam::verify
