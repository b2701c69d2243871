#pragma once
// Shared test inputs of module post: shipped machines, hand-built toolpaths, LinuxCNC's rs274.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "helicam/post/gcode.hpp"
#include "helicam/post/kinematics.hpp"
#include "helicam/post/machine.hpp"
#include "helicam/post/moves.hpp"
#include "helicam/post/program.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::post::test {

inline constexpr double kDeg = std::numbers::pi / 180.0;

inline std::filesystem::path machines_dir() { return std::filesystem::path(HELICAM_SOURCE_DIR) / "postprocessors"; }
inline Machine shipped(const std::string& name) { return read_machine(machine_file(machines_dir(), name)); }
inline const std::vector<std::string>& shipped_names() {
  static const std::vector<std::string> names = {"linuxcnc-xyzc", "linuxcnc-xyzac-trt", "fanuc-xyzac-tcp",
                                                 "sinumerik-xyzbc-traori", "heidenhain-xyzac-tcpm"};
  return names;
}

inline toolpath::Pose pose_at(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, toolpath::FeedKind feed) {
  toolpath::Pose p;
  p.center_mm = centre;
  p.axis = axis.normalized();
  p.feed = feed;
  p.phi_rad = std::atan2(centre.y(), centre.x());
  return p;
}

/// The axis tilted by `tilt` from +z toward -radial at angle phi (rotates with a screw).
inline Eigen::Vector3d tilted(double phi, double tilt) {
  return {-std::sin(tilt) * std::cos(phi), -std::sin(tilt) * std::sin(phi), std::cos(tilt)};
}

/// A small fixed toolpath: rapid above r = 30, plunge, helix screw at r = 30, radial link out to r = 45,
/// helix screw back at r = 45, retract. `tilt` > 0 tilts the axis (5-axis machines) and adds a tilt change.
inline toolpath::Toolpath sample_path(double tilt = 0.0) {
  using toolpath::FeedKind;
  toolpath::Toolpath tp;
  tp.ball_radius_mm = 3.0;
  const auto add_linear = [&](const toolpath::Pose& p) {
    tp.poses.push_back(p);
    tp.moves.emplace_back(toolpath::LinearMove{});
  };
  const auto add_screw = [&](double angle, double pitch, FeedKind kind) {
    const toolpath::ScrewMove s{angle, pitch};
    toolpath::Pose p = toolpath::screw_pose(tp.poses.back(), s, angle);
    p.feed = kind;
    tp.poses.push_back(p);
    tp.moves.emplace_back(s);
  };
  tp.poses.push_back(pose_at({30.0, 0.0, 25.0}, tilted(0.0, tilt), FeedKind::Rapid));
  add_linear(pose_at({30.0, 0.0, 6.0}, tilted(0.0, tilt), FeedKind::Plunge));
  add_screw(1.5, 0.4, FeedKind::Feed);
  const double phi = 1.5;
  const double tilt2 = tilt > 0.0 ? tilt + 10.0 * kDeg : 0.0;
  const Eigen::Vector3d at = tp.poses.back().center_mm;
  add_linear(pose_at({45.0 * std::cos(phi), 45.0 * std::sin(phi), at.z() - 0.5}, tilted(phi, tilt2), FeedKind::Link));
  add_screw(-4.0, 0.25, FeedKind::Feed);  // more than 180 deg, backwards
  const Eigen::Vector3d end = tp.poses.back().center_mm;
  add_linear(pose_at(end + Eigen::Vector3d(0.0, 0.0, 15.0), tp.poses.back().axis, FeedKind::Retract));
  return tp;
}

struct Canon {
  std::array<double, 6> v{};  // x y z a b c as printed (mm, deg)
  bool feed = false;
};

struct Rs274Result {
  int exit_code = -1;
  std::string stderr_text;
  std::vector<Canon> motions;
};

/// Runs LinuxCNC's standalone interpreter on the program in a fresh temporary directory.
inline Rs274Result run_rs274(const std::string& program, const std::string& tag) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("helicam-post-rs274-" + tag);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "tool.tbl") << "T1 P1 Z0.0 D0.236 ;ball 6 mm\n";
  std::ofstream(dir / "prog.ngc") << program;
  const std::string cmd = "cd '" + dir.string() + "' && " HELICAM_RS274 " -t tool.tbl -g prog.ngc out.canon 2> err.txt > /dev/null";
  Rs274Result r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(dir / "err.txt");
  // rs274 says "executing" on stderr when it starts; everything else there is a problem.
  std::string line;
  while (std::getline(err, line)) {
    if (line != "executing") r.stderr_text += line + "\n";
  }
  std::ifstream canon(dir / "out.canon");
  while (std::getline(canon, line)) {
    const bool feed = line.find("STRAIGHT_FEED(") != std::string::npos;
    const bool trav = line.find("STRAIGHT_TRAVERSE(") != std::string::npos;
    if (!feed && !trav) continue;
    std::string args = line.substr(line.find('(') + 1);
    args = args.substr(0, args.find(')'));
    for (char& c : args) if (c == ',') c = ' ';
    std::istringstream in(args);
    Canon c;
    c.feed = feed;
    for (double& x : c.v) in >> x;
    r.motions.push_back(c);
  }
  std::filesystem::remove_all(dir);
  return r;
}

/// Machine joints from an rs274 canonical position.
inline Joints joints_of(const Machine& m, const Canon& c) {
  Joints j;
  j.xyz_mm = {c.v[0], c.v[1], c.v[2]};
  for (std::size_t i = 0; i < m.rotary.size(); ++i) {
    const std::size_t slot = static_cast<std::size_t>(3 + (m.rotary[i].letter - 'A'));
    j.rotary_rad[i] = c.v[slot] * kDeg;
  }
  return j;
}

inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace helicam::post::test
