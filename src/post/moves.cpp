#include "helicam/post/moves.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace helicam::post {

namespace {

Eigen::Vector3d rot_z(const Eigen::Vector3d& v, double u) {
  const double c = std::cos(u);
  const double s = std::sin(u);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

ToolPose tool_pose(const toolpath::Pose& p, double r) {
  ToolPose t;
  t.axis = p.axis.normalized();
  t.tip_mm = p.center_mm - r * t.axis;
  return t;
}

Eigen::Vector3d slerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t) {
  const double c = std::clamp(a.dot(b), -1.0, 1.0);
  const double w = std::acos(c);
  if (w < 1e-12) return ((1.0 - t) * a + t * b).normalized();
  const double s = std::sin(w);
  return (std::sin((1.0 - t) * w) / s * a + std::sin(t * w) / s * b).normalized();
}

}  // namespace

ToolPose screw_at(const ToolPose& from, double pitch, double u) {
  ToolPose p;
  p.tip_mm = rot_z(from.tip_mm, u) + Eigen::Vector3d(0.0, 0.0, pitch * u);
  p.axis = rot_z(from.axis, u);
  return p;
}

ToolPose linear_at(const ToolPose& from, const ToolPose& to, double r, double t) {
  const Eigen::Vector3d c0 = from.tip_mm + r * from.axis;
  const Eigen::Vector3d c1 = to.tip_mm + r * to.axis;
  ToolPose p;
  p.axis = slerp(from.axis, to.axis, t);
  p.tip_mm = (1.0 - t) * c0 + t * c1 - r * p.axis;
  return p;
}

MoveList to_moves(const toolpath::Toolpath& path, const MoveSettings& s) {
  MoveList out;
  out.ball_radius_mm = path.ball_radius_mm;
  const double r = path.ball_radius_mm;
  out.moves.emplace_back(ToolChange{s.tool_number, s.tool_length_mm, r, s.tool_name});
  out.moves.emplace_back(Spindle{s.spindle_rpm, true});
  if (path.poses.empty()) {
    out.moves.emplace_back(Spindle{0.0, true});
    return out;
  }
  out.moves.emplace_back(Rapid{tool_pose(path.poses.front(), r), 0});
  bool coolant_on = false;
  for (std::size_t i = 0; i < path.moves.size(); ++i) {
    const toolpath::Pose& to = path.poses[i + 1];
    const int index = static_cast<int>(i + 1);
    const ToolPose target = tool_pose(to, r);
    double feed = s.feed_mm_per_min;
    switch (to.feed) {
      case toolpath::FeedKind::Rapid: feed = 0.0; break;
      case toolpath::FeedKind::Feed: feed = s.feed_mm_per_min; break;
      case toolpath::FeedKind::Link: feed = s.link_feed_mm_per_min; break;
      case toolpath::FeedKind::Plunge:
      case toolpath::FeedKind::Retract: feed = s.plunge_feed_mm_per_min; break;
    }
    if (to.feed != toolpath::FeedKind::Rapid && !coolant_on && s.coolant != CoolantMode::Off) {
      out.moves.emplace_back(Coolant{s.coolant});
      coolant_on = true;
    }
    if (const auto* screw = std::get_if<toolpath::ScrewMove>(&path.moves[i])) {
      out.moves.emplace_back(ScrewFeed{target, screw->angle_rad, screw->pitch_mm_per_rad,
                                       feed > 0.0 ? feed : s.link_feed_mm_per_min, index});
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
