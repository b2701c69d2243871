#include <algorithm>
#include <cmath>

#include "helicam/core/error.hpp"
#include "helicam/report_html/setup_sheet.hpp"

namespace helicam::report_html {

namespace {

/// Distance of p from the segment a-b [mm].
double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Indices of the points kept: the ends, every change of kind, and whatever a greedy run of chords within
/// `tolerance` from the last kept point cannot cover.
std::vector<std::size_t> simplified(const std::vector<toolpath::Pose>& poses, double tolerance) {
  std::vector<std::size_t> kept;
  if (poses.empty()) return kept;
  kept.push_back(0);
  std::size_t anchor = 0;
  for (std::size_t i = 1; i + 1 < poses.size(); ++i) {
    const bool kind_change = poses[i + 1].feed != poses[i].feed;
    bool covered = !kind_change;
    // The chord anchor -> i + 1 must stay within the tolerance of every point after the anchor up to i.
    for (std::size_t j = anchor + 1; covered && j <= i; ++j) {
      covered = segment_distance(poses[j].center_mm, poses[anchor].center_mm, poses[i + 1].center_mm) <= tolerance;
    }
    if (!covered || i - anchor >= 64) {
      kept.push_back(i);
      anchor = i;
    }
  }
  if (poses.size() > 1) kept.push_back(poses.size() - 1);
  return kept;
}

}  // namespace

DrawnPath drawn_path(const toolpath::Toolpath& path, const SceneOptions& options) {
  if (!(options.path_tolerance_mm > 0.0) || options.max_path_points < 2) {
    throw core::InvalidInput({{"", "path_tolerance_mm", 0, 0, std::to_string(options.path_tolerance_mm),
                               "the drawn path needs a tolerance > 0 and max_path_points >= 2"}});
  }
  const toolpath::Toolpath fine = toolpath::sampled(path, options.path_tolerance_mm);
  std::vector<std::size_t> kept;
  for (double tol = options.path_tolerance_mm;; tol *= 2.0) {
    kept = simplified(fine.poses, tol);
    if (kept.size() <= options.max_path_points) break;
  }
  DrawnPath drawn;
  drawn.points_mm.reserve(3 * kept.size());
  for (const std::size_t i : kept) {
    const toolpath::Pose& p = fine.poses[i];
    for (int k = 0; k < 3; ++k) drawn.points_mm.push_back(static_cast<float>(p.center_mm[k]));
    drawn.kinds.push_back(static_cast<std::uint8_t>(p.feed));
    const double tilt = std::acos(std::clamp(p.axis.normalized().z(), -1.0, 1.0)) * 180.0 / M_PI;
    drawn.tilt_deg.push_back(static_cast<std::uint8_t>(std::lround(tilt)));
  }
  return drawn;
}

std::vector<double> tool_profile_mm(const toolpath::Tool& tool) {
  std::vector<double> rz = {0.0, 0.0};
  for (const toolpath::ToolSection& s : toolpath::envelope(tool)) {
    if (s.part == toolpath::ToolPart::End) {
      // The flat bottom out to R - r (none for a ball), then the corner (the ball's sphere, the bull's torus)
      // sampled between the section's stations (none for a flat end).
      constexpr int kSteps = 8;
      const double bottom = tool.radius_mm - toolpath::corner_radius_of(tool);
      if (bottom > 0.0) rz.insert(rz.end(), {bottom, 0.0});
      const int steps = s.z_end_mm > s.z_begin_mm ? kSteps : 0;
      for (int i = 1; i <= steps; ++i) {
        const double z = s.z_begin_mm + (s.z_end_mm - s.z_begin_mm) * i / steps;
        rz.insert(rz.end(), {toolpath::cutting_radius_mm(tool, z), z});
      }
    } else {
      rz.insert(rz.end(), {s.r_begin_mm, s.z_begin_mm, s.r_end_mm, s.z_end_mm});
    }
  }
  rz.insert(rz.end(), {0.0, rz.back()});  // closed on the axis at the top
  return rz;
}

DrawnDeviation drawn_deviation(int nx, int ny, double x0_mm, double y0_mm, double cell_mm,
                               const std::vector<float>& deviation_mm, const std::vector<double>& z_mm,
                               double gouge_limit_mm, double scallop_limit_mm, const SceneOptions& options) {
  const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  if (nx < 1 || ny < 1 || deviation_mm.size() != cells || z_mm.size() != cells || options.max_deviation_points < 1) {
    throw core::InvalidInput({{"", "deviation", 0, 0, std::to_string(deviation_mm.size()),
                               "the deviation grid needs nx * ny deviations and heights"}});
  }
  std::size_t finite = 0;
  for (const float d : deviation_mm) finite += std::isfinite(d) ? 1 : 0;
  int stride = 1;
  while (finite / (static_cast<std::size_t>(stride) * stride) > options.max_deviation_points) ++stride;
  DrawnDeviation drawn;
  drawn.cell_mm = cell_mm * stride;
  drawn.gouge_limit_mm = gouge_limit_mm;
  drawn.scallop_limit_mm = scallop_limit_mm;
  for (int j = 0; j < ny; j += stride) {
    for (int i = 0; i < nx; i += stride) {
      const std::size_t c = static_cast<std::size_t>(j) * nx + i;
      if (!std::isfinite(deviation_mm[c]) || !std::isfinite(z_mm[c])) continue;
      drawn.points_mm.insert(drawn.points_mm.end(), {static_cast<float>(x0_mm + i * cell_mm),
                                                     static_cast<float>(y0_mm + j * cell_mm),
                                                     static_cast<float>(z_mm[c])});
      drawn.deviation_mm.push_back(deviation_mm[c]);
    }
  }
  return drawn;
}

}  // namespace helicam::report_html
