#include "helicam/post/program.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "helicam/core/error.hpp"

namespace helicam::post {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Joints lerp(const Joints& a, const Joints& b, double t) {
  Joints j;
  j.xyz_mm = (1.0 - t) * a.xyz_mm + t * b.xyz_mm;
  for (std::size_t i = 0; i < 2; ++i) j.rotary_rad[i] = (1.0 - t) * a.rotary_rad[i] + t * b.rotary_rad[i];
  return j;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// Builds the blocks of one program.
class Builder {
 public:
  Builder(const MoveList& moves, const Machine& machine, const ProgramOptions& options)
      : moves_(moves), m_(machine), o_(options) {
    out_.machine = machine.name;
  }

  MachineProgram run() {
    for (std::size_t i = 0; i < moves_.moves.size(); ++i) {
      move_ = static_cast<int>(i);
      std::visit([this](const auto& mv) { handle(mv); }, moves_.moves[i]);
    }
    retract();
    return std::move(out_);
  }

 private:
  // Motion -----------------------------------------------------------------------------------------------
  Joints solve(const ToolPose& pose, const Joints& hint, int index) const {
    Joints j = inverse(m_, pose, hint, index, o_.ik, o_.tool_length_mm);
    if (o_.quantize_rotary && !m_.rotary.empty()) {
      for (std::size_t i = 0; i < m_.rotary.size(); ++i) {
        const double q = std::pow(10.0, m_.dialect.decimals_for(m_.rotary[i].letter));
        j.rotary_rad[i] = std::round(j.rotary_rad[i] / kDeg * q) / q * kDeg;
      }
      j.xyz_mm = linear_joints(m_, j.rotary_rad, pose.tip_mm, o_.tool_length_mm);
      std::string why;
      if (!within_limits(m_, j, &why)) return inverse(m_, pose, hint, index, o_.ik, o_.tool_length_mm);
    }
    return j;
  }

  MotionBlock block(const Joints& j, const ToolPose& planned, bool rapid, int index) const {
    MotionBlock b;
    b.rapid = rapid;
    b.joints = j;
    b.program = j;
    if (m_.interpolation == Interpolation::Tcp) b.program.xyz_mm = planned.tip_mm + m_.work_offset_mm;
    b.planned = planned;
    b.pose_index = index;
    b.move = move_;
    return b;
  }

  void push(MotionBlock b) {
    last_ = b;
    has_last_ = true;
    add_block(std::move(b));
  }

  /// Appends a motion block, within the options' bound.
  void add_block(MotionBlock b) {
    if (static_cast<std::size_t>(out_.stats.motion_blocks) >= o_.max_blocks) {
      core::Diagnostic d = core::problem("max_blocks", static_cast<double>(o_.max_blocks),
                                         fmt::format("the program for {} would hold more motion blocks than this "
                                                     "(stopped at move {} of {}); loosen the post tolerance or "
                                                     "raise the limit",
                                                     m_.name, move_ + 1, moves_.moves.size()));
      throw core::InvalidInput({d});
    }
    ++out_.stats.motion_blocks;
    out_.items.emplace_back(std::move(b));
  }

  /// Safe positioning to the first pose: up to the safe height, rotaries, X Y at the safe height, down.
  void approach(const ToolPose& pose, int index) {
    const Joints j = solve(pose, Joints{}, index);
    MotionBlock up = block(j, pose, true, -1);
    up.move = -1;
    up.program.xyz_mm.z() = m_.safe_z_mm;
    up.joints.xyz_mm.z() = m_.safe_z_mm;
    up.only = {'Z'};
    MotionBlock turn = up;
    turn.only.clear();
    for (const RotaryAxis& a : m_.rotary) turn.only.push_back(a.letter);
    MotionBlock over = up;
    over.only = {'X', 'Y'};
    add_block(up);
    if (!turn.only.empty()) add_block(turn);
    add_block(over);
    MotionBlock down = block(j, pose, true, index);
    down.only = {'Z'};
    if (m_.interpolation == Interpolation::Tcp) down.only = {'X', 'Y', 'Z'};
    push(down);
    pose_ = pose;
  }

  void retract() {
    if (!has_last_ || retracted_) return;
    MotionBlock up = last_;
    up.rapid = true;
    up.pose_index = -1;
    up.move = -1;
    up.inverse_time = false;
    up.program.xyz_mm.z() = m_.safe_z_mm;
    up.joints.xyz_mm.z() = m_.safe_z_mm;
    up.only = {'Z'};
    add_block(up);
    retracted_ = true;
  }

  void handle(const Rapid& r) {
    if (!has_last_) {
      approach(r.to, r.pose_index);
      return;
    }
    const Joints j = solve(r.to, last_.joints, r.pose_index);
    push(block(j, r.to, true, r.pose_index));
    pose_ = r.to;
  }

  void handle(const LinearFeed& f) {
    if (!has_last_) approach(f.to, f.pose_index);
    const ToolPose from = pose_;
    const double r = moves_.ball_radius_mm;
    const auto planned = [&](double t) { return linear_at(from, f.to, r, t); };
    const double length = ((f.to.tip_mm + r * f.to.axis) - (from.tip_mm + r * from.axis)).norm();
    feed_move(planned, nullptr, f.feed_mm_per_min, length, f.pose_index, angle_between(from.axis, f.to.axis), 0.0);
    pose_ = f.to;
  }

  void handle(const ScrewFeed& s) {
    if (!has_last_) approach(s.to, s.pose_index);
    ++out_.stats.screw_moves;
    const ToolPose from = pose_;
    const auto planned = [&](double t) { return screw_at(from, s.pitch_mm_per_rad, t * s.angle_rad); };
    const Eigen::Vector3d c = from.tip_mm + moves_.ball_radius_mm * from.axis;
    const double length = std::abs(s.angle_rad) * std::hypot(std::hypot(c.x(), c.y()), s.pitch_mm_per_rad);
    const int before = out_.stats.motion_blocks;
    feed_move(planned, &s, s.feed_mm_per_min, length, s.pose_index, 0.0, s.angle_rad);
    if (out_.stats.motion_blocks - before == 1) ++out_.stats.screw_single_blocks;
    pose_ = s.to;
  }

  void handle(const ToolChange& t) {
    retract();
    out_.items.emplace_back(t);
  }
  void handle(const Spindle& s) {
    if (s.rpm <= 0.0) retract();
    out_.items.emplace_back(s);
  }
  void handle(const Coolant& c) { out_.items.emplace_back(c); }
  void handle(const Dwell& d) { out_.items.emplace_back(d); }
  void handle(const Comment& c) { out_.items.emplace_back(c); }

  template <class Planned>
  void feed_move(const Planned& planned, const ScrewFeed* screw, double feed, double length, int index,
                 double axis_turn_rad, double screw_angle_rad) {
    retracted_ = false;
    const Joints start = last_.joints;
    double rate = 0.0;
    const int k = screw ? screw_rotary(m_, start, rate) : -1;
    const auto hint_at = [&](double t, const Joints& previous) {
      Joints h = previous;
      if (k >= 0) h.rotary_rad[static_cast<std::size_t>(k)] = start.rotary_rad[static_cast<std::size_t>(k)] + rate * screw_angle_rad * t;
      return h;
    };
    // March along the move to follow the IK branch continuously to its end.
    const int march = std::max({1, static_cast<int>(std::ceil(axis_turn_rad / (5.0 * kDeg))),
                                static_cast<int>(std::ceil(std::abs(screw_angle_rad) / (10.0 * kDeg)))});
    Joints end = start;
    for (int i = 1; i <= march; ++i) {
      const double t = static_cast<double>(i) / march;
      end = solve(planned(t), hint_at(t, end), index);
    }
    MotionBlock b0 = last_;
    MotionBlock b1 = block(end, planned(1.0), false, index);
    piece(planned, hint_at, b0, 0.0, b1, 1.0, 0, feed, length, index);
  }

  template <class Planned, class Hint>
  void piece(const Planned& planned, const Hint& hint_at, const MotionBlock& b0, double t0, const MotionBlock& b1,
             double t1, int depth, double feed, double length, int index) {
    double tip_dev = 0.0;
    double axis_dev = 0.0;
    const int n = std::max(o_.samples_per_block, 1);
    for (int i = 1; i <= n + 1; ++i) {
      const double s = static_cast<double>(i) / (n + 1);
      const ToolPose got = interpolate(m_, b0, b1, s, o_.tool_length_mm);
      const ToolPose want = planned(t0 + s * (t1 - t0));
      tip_dev = std::max(tip_dev, (got.tip_mm - want.tip_mm).norm());
      axis_dev = std::max(axis_dev, angle_between(got.axis, want.axis));
    }
    if (tip_dev > o_.tip_tolerance_mm || axis_dev > o_.axis_tolerance_rad) {
      if (depth >= o_.max_split_depth) {
        core::Diagnostic d;
        d.file = m_.source.string();
        d.key = "machine.interpolation";
        d.line = m_.line_of(d.key);
        d.message = fmt::format(
            "the move to pose {} cannot be followed within tip {} mm / axis {} rad after {} bisections "
            "(deviation {} mm, {} rad): it passes too near a kinematic singularity or a branch change",
            index, core::format_number(o_.tip_tolerance_mm), core::format_number(o_.axis_tolerance_rad), depth,
            core::format_number(tip_dev), core::format_number(axis_dev));
        throw core::InvalidInput({d});
      }
      const double tm = 0.5 * (t0 + t1);
      const Joints jm = solve(planned(tm), hint_at(tm, lerp(b0.joints, b1.joints, 0.5)), index);
      const MotionBlock bm = block(jm, planned(tm), false, -1);
      ++out_.stats.split_blocks;
      piece(planned, hint_at, b0, t0, bm, tm, depth + 1, feed, length, index);
      piece(planned, hint_at, bm, tm, b1, t1, depth + 1, feed, length, index);
      return;
    }
    out_.stats.max_tip_deviation_mm = std::max(out_.stats.max_tip_deviation_mm, tip_dev);
    out_.stats.max_axis_deviation_rad = std::max(out_.stats.max_axis_deviation_rad, axis_dev);
    MotionBlock b = b1;
    set_feed(b, b0, feed, length * (t1 - t0));
    push(std::move(b));
  }

  void set_feed(MotionBlock& b, const MotionBlock& from, double feed, double length) const {
    bool rotary_motion = false;
    double time = length / std::max(feed, 1e-9);
    for (std::size_t i = 0; i < m_.rotary.size(); ++i) {
      const double d = std::abs(b.program.rotary_rad[i] - from.program.rotary_rad[i]);
      if (d > 1e-12) rotary_motion = true;
      time = std::max(time, d / m_.rotary[i].max_feed_rad_per_min);
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const auto e = static_cast<Eigen::Index>(i);
      time = std::max(time, std::abs(b.joints.xyz_mm[e] - from.joints.xyz_mm[e]) / m_.linear[i].max_feed_mm_per_min);
    }
    if (rotary_motion && m_.dialect.feed_mode == FeedMode::InverseTimeForRotary) {
      b.inverse_time = true;
      b.feed = 1.0 / std::max(time, o_.min_block_time_min);
    } else {
      b.inverse_time = false;
      b.feed = feed;
    }
  }

  const MoveList& moves_;
  const Machine& m_;
  const ProgramOptions& o_;
  MachineProgram out_;
  MotionBlock last_;
  bool has_last_ = false;
  bool retracted_ = false;
  ToolPose pose_;
  int move_ = -1;
};

}  // namespace

ToolPose interpolate(const Machine& m, const MotionBlock& from, const MotionBlock& to, double t, double tool_length_mm) {
  if (m.interpolation == Interpolation::Joint) return forward(m, lerp(from.joints, to.joints, t), tool_length_mm);
  ToolPose p;
  p.tip_mm = (1.0 - t) * from.program.xyz_mm + t * to.program.xyz_mm - m.work_offset_mm;
  p.axis = forward_axis(m, lerp(from.joints, to.joints, t).rotary_rad);
  return p;
}

MachineProgram make_program(const MoveList& moves, const Machine& machine, const ProgramOptions& options) {
  return Builder(moves, machine, options).run();
}

}  // namespace helicam::post
