#include "helicam/verify/positions.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "helicam/core/parallel.hpp"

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

ProgramMotion positions_along(const post::MachineProgram& program, const post::Machine& machine, double R,
                              double step_mm, double tool_length_mm, const core::Execution& execution, double rise_mm) {
  std::vector<const post::MotionBlock*> blocks;
  for (const post::ProgramItem& item : program.items) {
    if (const auto* block = std::get_if<post::MotionBlock>(&item)) blocks.push_back(block);
  }
  // Positions per block, then every feed block's positions into its own slots of one vector sized once (the
  // positions of a long program are hundreds of MB: no reallocation, and the blocks side by side on the threads).
  std::vector<std::size_t> count(blocks.size(), 0);
  core::parallel_for(blocks.size(), execution, [&](std::size_t i) {
    if (i == 0) {
      count[i] = 1;
      return;
    }
    constexpr int kProbe = 8;
    double length = 0.0, rise = 0.0;
    Eigen::Vector3d last = post::interpolate(machine, *blocks[i - 1], *blocks[i], 0.0, tool_length_mm).tip_mm;
    for (int k = 1; k <= kProbe; ++k) {
      const Eigen::Vector3d p =
          post::interpolate(machine, *blocks[i - 1], *blocks[i], double(k) / kProbe, tool_length_mm).tip_mm;
      length += (p - last).norm();
      rise += std::abs(p.z() - last.z());
      last = p;
    }
    const double n = std::max({1.0, std::ceil(length / step_mm), std::ceil(rise / rise_mm)});
    count[i] = static_cast<std::size_t>(std::min(n, 1e9));
  });
  ProgramMotion motion;
  std::vector<std::size_t> first(blocks.size(), 0);  // feed block: its first slot; rapid block: its index in rapids
  std::size_t feeds = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i]->rapid) {
      first[i] = motion.rapids.size();
      motion.rapids.push_back({feeds, i, std::vector<ToolPosition>(count[i])});
    } else {
      first[i] = feeds;
      feeds += count[i];
    }
  }
  motion.positions.resize(feeds);
  const auto centre = [R](const post::ToolPose& p) { return ToolPosition{p.tip_mm + R * p.axis, p.axis}; };
  core::parallel_for(blocks.size(), execution, [&](std::size_t i) {
    ToolPosition* out = blocks[i]->rapid ? motion.rapids[first[i]].positions.data() : motion.positions.data() + first[i];
    const std::size_t n = count[i];
    for (std::size_t k = 1; k <= n; ++k) {
      out[k - 1] = centre(post::interpolate(machine, *blocks[i == 0 ? 0 : i - 1], *blocks[i],
                                            static_cast<double>(k) / static_cast<double>(n), tool_length_mm));
    }
  });
  return motion;
}

}  // namespace helicam::verify
