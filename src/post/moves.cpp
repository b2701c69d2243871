#include "helicam/post/moves.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "helicam/core/frames.hpp"

namespace helicam::post {

namespace {

ToolPose tool_pose(const toolpath::Pose& p, double r) {
  ToolPose t;
  t.axis = p.axis.normalized();
  t.tip_mm = p.center_mm - r * t.axis;
  return t;
}

/// Geometric tolerances of the pivot recognition: the poses were computed as exact points of the arc, so
/// anything beyond rounding means the run is not one arc.
constexpr double kArcPointTolerance_mm = 1e-9;
constexpr double kArcAxisTolerance_rad = 1e-12;
/// Pivots turn the normal by well under half a turn; an arc block of half a turn or more is ambiguous.
constexpr double kMaxArcAngle_rad = 0.9 * std::numbers::pi;

/// The crest pivot that starts with move `first` (from poses[first] to poses[first + 1]): the index of the
/// pose where the arc ends (> first), or `first` when no arc starts there.
std::size_t pivot_end(const toolpath::Toolpath& path, std::size_t first, Eigen::Vector3d& normal, double& angle) {
  const auto& poses = path.poses;
  const double R = path.ball_radius_mm;
  const toolpath::Pose& a = poses[first];
  if (first + 1 >= poses.size() || !(poses[first + 1].flags & toolpath::kFlagCrestPivot) || R <= 0.0) return first;
  const Eigen::Vector3d E = poses[first + 1].contact_mm;
  const auto on_arc = [&](const toolpath::Pose& p) {
    return (p.contact_mm - E).norm() <= kArcPointTolerance_mm && core::angle_between(p.axis, a.axis) <= kArcAxisTolerance_rad &&
           std::abs((p.center_mm - E).norm() - R) <= kArcPointTolerance_mm && p.feed != toolpath::FeedKind::Rapid;
  };
  if (!on_arc(a)) return first;
  // The run: every following pose on the circle, interior poses flagged, linear moves only.
  std::size_t last = first;
  while (last + 1 < poses.size() && std::holds_alternative<toolpath::LinearMove>(path.moves[last]) &&
         on_arc(poses[last + 1])) {
    ++last;
    if (!(poses[last].flags & toolpath::kFlagCrestPivot)) break;
  }
  if (last < first + 2) return first;
  const Eigen::Vector3d m0 = (a.center_mm - E) / R;
  const Eigen::Vector3d m1 = (poses[last].center_mm - E) / R;
  const Eigen::Vector3d n = m0.cross(m1);
  if (n.norm() < 1e-9) return first;
  normal = n.normalized();
  angle = std::atan2(n.norm(), m0.dot(m1));
  if (angle > kMaxArcAngle_rad) return first;
  // Every pose in the plane of the circle, at increasing angles.
  double previous = 0.0;
  for (std::size_t i = first + 1; i <= last; ++i) {
    const Eigen::Vector3d m = (poses[i].center_mm - E) / R;
    if (std::abs(m.dot(normal)) > kArcPointTolerance_mm / R) return first;
    const double u = std::atan2(m0.cross(m).dot(normal), m0.dot(m));
    if (u <= previous) return first;
    previous = u;
  }
  return last;
}

}  // namespace

ToolPose arc_at(const ToolPose& from, const Eigen::Vector3d& c, const Eigen::Vector3d& normal, double u) {
  ToolPose p;
  p.tip_mm = c + Eigen::AngleAxisd(u, normal) * (from.tip_mm - c);
  p.axis = from.axis;
  return p;
}

ToolPose screw_at(const ToolPose& from, double pitch, double u) {
  ToolPose p;
  p.tip_mm = core::rot_z(from.tip_mm, u) + Eigen::Vector3d(0.0, 0.0, pitch * u);
  p.axis = core::rot_z(from.axis, u);
  return p;
}

ToolPose linear_at(const ToolPose& from, const ToolPose& to, double r, double t) {
  const Eigen::Vector3d c0 = from.tip_mm + r * from.axis;
  const Eigen::Vector3d c1 = to.tip_mm + r * to.axis;
  ToolPose p;
  p.axis = core::slerp(from.axis, to.axis, t);
  p.tip_mm = (1.0 - t) * c0 + t * c1 - r * p.axis;
  return p;
}

MoveList to_moves(const toolpath::Toolpath& path, const MoveSettings& s) {
  MoveList out;
  out.cl_height_mm = toolpath::cl_height_mm(path);
  const double r = out.cl_height_mm;
  out.moves.emplace_back(ToolChange{s.tool_number, s.tool_length_mm, path.ball_radius_mm, s.tool_name});
  out.moves.emplace_back(Spindle{s.spindle_rpm, true});
  if (path.poses.empty()) {
    out.moves.emplace_back(Spindle{0.0, true});
    return out;
  }
  out.moves.emplace_back(Rapid{tool_pose(path.poses.front(), r), 0});
  const double link_feed = s.link_feed_mm_per_min.value_or(s.feed_mm_per_min);
  const double plunge_feed = s.plunge_feed_mm_per_min.value_or(0.5 * s.feed_mm_per_min);
  bool coolant_on = false;
  for (std::size_t i = 0; i < path.moves.size(); ++i) {
    Eigen::Vector3d normal;
    double angle = 0.0;
    if (const std::size_t last = pivot_end(path, i, normal, angle); last > i) {
      const toolpath::Pose& to = path.poses[last];
      const Eigen::Vector3d centre = to.contact_mm - r * to.axis.normalized();
      const double feed = to.feed == toolpath::FeedKind::Link ? link_feed : s.feed_mm_per_min;
      if (!coolant_on && s.coolant != CoolantMode::Off) {
        out.moves.emplace_back(Coolant{s.coolant});
        coolant_on = true;
      }
      out.moves.emplace_back(ArcFeed{tool_pose(to, r), centre, normal, angle, feed, static_cast<int>(last),
                                    static_cast<int>(last - i)});
      i = last - 1;
      continue;
    }
    const toolpath::Pose& to = path.poses[i + 1];
    const int index = static_cast<int>(i + 1);
    const ToolPose target = tool_pose(to, r);
    double feed = s.feed_mm_per_min;
    switch (to.feed) {
      case toolpath::FeedKind::Rapid: feed = 0.0; break;
      case toolpath::FeedKind::Feed: feed = s.feed_mm_per_min; break;
      case toolpath::FeedKind::Link: feed = link_feed; break;
      case toolpath::FeedKind::Plunge:
      case toolpath::FeedKind::Retract: feed = plunge_feed; break;
    }
    if (to.feed != toolpath::FeedKind::Rapid && !coolant_on && s.coolant != CoolantMode::Off) {
      out.moves.emplace_back(Coolant{s.coolant});
      coolant_on = true;
    }
    if (const auto* screw = std::get_if<toolpath::ScrewMove>(&path.moves[i])) {
      out.moves.emplace_back(ScrewFeed{target, screw->angle_rad, screw->pitch_mm_per_rad,
                                       feed > 0.0 ? feed : link_feed, index});
    } else if (to.feed == toolpath::FeedKind::Rapid) {
      out.moves.emplace_back(Rapid{target, index});
    } else {
      out.moves.emplace_back(LinearFeed{target, feed, index});
    }
  }
  if (coolant_on) out.moves.emplace_back(Coolant{CoolantMode::Off});
  out.moves.emplace_back(Spindle{0.0, true});
  return out;
}

}  // namespace helicam::post
