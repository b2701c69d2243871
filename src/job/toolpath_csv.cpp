#include "helicam/job/toolpath_csv.hpp"

#include <fmt/format.h>

namespace helicam::job {

namespace {

const char* feed_name(toolpath::FeedKind k) {
  switch (k) {
    case toolpath::FeedKind::Rapid: return "rapid";
    case toolpath::FeedKind::Feed: return "feed";
    case toolpath::FeedKind::Link: return "link";
    case toolpath::FeedKind::Plunge: return "plunge";
    case toolpath::FeedKind::Retract: return "retract";
  }
  return "?";
}

}  // namespace

std::string toolpath_csv(const toolpath::Toolpath& path) {
  std::string out =
      "pose,move,screw_angle_rad,screw_pitch_mm_per_rad,feed,pass,center_x_mm,center_y_mm,center_z_mm,axis_x,axis_y,"
      "axis_z,contact_x_mm,contact_y_mm,contact_z_mm,flank,flank2,r_mm,phi_rad,flags\n";
  out.reserve(out.size() + path.poses.size() * 260);
  for (std::size_t i = 0; i < path.poses.size(); ++i) {
    const toolpath::Pose& p = path.poses[i];
    const char* move = "start";
    double angle = 0.0;
    double pitch = 0.0;
    if (i > 0) {
      if (const auto* screw = std::get_if<toolpath::ScrewMove>(&path.moves[i - 1])) {
        move = "screw";
        angle = screw->angle_rad;
        pitch = screw->pitch_mm_per_rad;
      } else {
        move = "line";
      }
    }
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", i, move,
                   angle, pitch, feed_name(p.feed), p.pass, p.center_mm.x(), p.center_mm.y(), p.center_mm.z(),
                   p.axis.x(), p.axis.y(), p.axis.z(), p.contact_mm.x(), p.contact_mm.y(), p.contact_mm.z(), p.flank,
                   p.flank2, p.r_mm, p.phi_rad, p.flags);
  }
  return out;
}

}  // namespace helicam::job
