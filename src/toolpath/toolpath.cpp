#include "helicam/toolpath/toolpath.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "helicam/core/frames.hpp"

namespace helicam::toolpath {

Pose screw_pose(const Pose& start, const ScrewMove& screw, double u) {
  Pose p = start;
  const Eigen::Vector3d lift(0.0, 0.0, screw.pitch_mm_per_rad * u);
  p.center_mm = core::rot_z(start.center_mm, u) + lift;
  p.contact_mm = core::rot_z(start.contact_mm, u) + lift;
  p.axis = core::rot_z(start.axis, u);
  p.phi_rad = start.phi_rad + u;
  return p;
}

bool screw_between(const Pose& a, const Pose& b, double pitch, double tol, ScrewMove& out) {
  const double u = b.phi_rad - a.phi_rad;
  const ScrewMove s{u, pitch};
  const Pose q = screw_pose(a, s, u);
  if ((q.center_mm - b.center_mm).norm() > tol || (q.contact_mm - b.contact_mm).norm() > tol ||
      (q.axis - b.axis).norm() > tol) {
    return false;
  }
  out = s;
  return true;
}

int screw_substeps(const Pose& start, const ScrewMove& screw, double chord_tol, double max_axis_step) {
  const double rho = std::hypot(start.center_mm.x(), start.center_mm.y());
  const double du = std::sqrt(8.0 * chord_tol / std::max(rho, 1e-12));
  const double n_chord = std::ceil(std::abs(screw.angle_rad) / du);
  const double horizontal = std::hypot(start.axis.x(), start.axis.y());
  const double n_axis = max_axis_step > 0.0 ? std::ceil(horizontal * std::abs(screw.angle_rad) / max_axis_step) : 1.0;
  return static_cast<int>(std::clamp(std::max(n_chord, n_axis), 1.0, 1e8));
}

std::vector<Pose> sample_screw(const Pose& start, const ScrewMove& screw, int steps) {
  std::vector<Pose> out;
  steps = std::max(steps, 1);
  out.reserve(static_cast<std::size_t>(steps));
  for (int i = 1; i <= steps; ++i) out.push_back(screw_pose(start, screw, screw.angle_rad * i / steps));
  return out;
}

bool along_part_axis(const Eigen::Vector3d& axis) {
  constexpr double kTolerance = 1e-9;
  return std::abs(axis.x()) <= kTolerance && std::abs(axis.y()) <= kTolerance && axis.z() > 0.0;
}

double cl_height_mm(const Toolpath& path) {
  Tool end;
  end.shape = path.shape;
  end.radius_mm = path.ball_radius_mm;
  end.corner_radius_mm = path.corner_radius_mm;
  return corner_radius_of(end);
}

Toolpath sampled(const Toolpath& path, double chord_tol, double max_axis_step) {
  Toolpath out;
  out.ball_radius_mm = path.ball_radius_mm;
  out.shape = path.shape;
  out.corner_radius_mm = path.corner_radius_mm;
  if (path.poses.empty()) return out;
  std::vector<std::size_t> map(path.poses.size());
  out.poses.push_back(path.poses.front());
  map[0] = 0;
  for (std::size_t i = 0; i < path.moves.size(); ++i) {
    if (const auto* s = std::get_if<ScrewMove>(&path.moves[i])) {
      const std::vector<Pose> pts = sample_screw(path.poses[i], *s, screw_substeps(path.poses[i], *s, chord_tol, max_axis_step));
      for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
        out.poses.push_back(pts[k]);
        out.moves.emplace_back(LinearMove{});
      }
    }
    out.poses.push_back(path.poses[i + 1]);
    out.moves.emplace_back(LinearMove{});
    map[i + 1] = out.poses.size() - 1;
  }
  out.passes = path.passes;
  for (PassInfo& p : out.passes) {
    p.first_pose = map[p.first_pose];
    p.last_pose = map[p.last_pose];
  }
  return out;
}

void reverse_chain(std::vector<Pose>& poses, std::vector<Move>& moves) {
  std::reverse(poses.begin(), poses.end());
  std::reverse(moves.begin(), moves.end());
  for (Move& m : moves) {
    if (auto* s = std::get_if<ScrewMove>(&m)) s->angle_rad = -s->angle_rad;
  }
}

double move_length_mm(const Toolpath& path, std::size_t i) {
  const Pose& a = path.poses[i];
  if (const auto* s = std::get_if<ScrewMove>(&path.moves[i])) {
    const double rho = std::hypot(a.center_mm.x(), a.center_mm.y());
    return std::abs(s->angle_rad) * std::hypot(rho, s->pitch_mm_per_rad);
  }
  return (path.poses[i + 1].center_mm - a.center_mm).norm();
}

double path_length_mm(const Toolpath& path) {
  double sum = 0.0;
  for (std::size_t i = 0; i < path.moves.size(); ++i) sum += move_length_mm(path, i);
  return sum;
}

}  // namespace helicam::toolpath
