#include "helicam/post/program.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "helicam/core/error.hpp"
#include "helicam/core/frames.hpp"
#include "helicam/core/units.hpp"

namespace helicam::post {

namespace {


Joints lerp(const Joints& a, const Joints& b, double t) {
  Joints j;
  j.xyz_mm = (1.0 - t) * a.xyz_mm + t * b.xyz_mm;
  for (std::size_t i = 0; i < 2; ++i) j.rotary_rad[i] = (1.0 - t) * a.rotary_rad[i] + t * b.rotary_rad[i];
  return j;
}

/// Builds the blocks of one program.
class Builder {
 public:
  Builder(const MoveList& moves, const Machine& machine, const ProgramOptions& options)
      : moves_(moves), m_(machine), o_(options) {
    out_.machine = machine.name;
    // For every move, the next arc reached from it by screws and straight feeds only, and the screws' turn on
    // the way (one backward pass, so that looking ahead costs nothing per move).
    const std::size_t n = moves.moves.size();
    next_arc_.assign(n + 1, -1);
    turn_to_arc_.assign(n + 1, 0.0);
    for (std::size_t i = n; i-- > 0;) {
      const CanonMove& mv = moves.moves[i];
      if (std::holds_alternative<ArcFeed>(mv)) {
        next_arc_[i] = static_cast<int>(i);
      } else if (!std::holds_alternative<Rapid>(mv) && !std::holds_alternative<ToolChange>(mv)) {
        next_arc_[i] = next_arc_[i + 1];
        turn_to_arc_[i] = turn_to_arc_[i + 1];
        if (const auto* sc = std::get_if<ScrewFeed>(&mv)) turn_to_arc_[i] += sc->angle_rad;
      }
    }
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
        j.rotary_rad[i] = std::round(j.rotary_rad[i] / core::degree * q) / q * core::degree;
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

  /// Keeps the linear joints of the block `b` follows where a feed block that turns a rotary would move them by less
  /// than 0.4 of the tip tolerance: the noise of solving X Y Z for a rounded rotary. LinuxCNC runs a G93 block whose
  /// linear motion is that small at the rotary's top speed, whatever its F (a roughing ring measured 8x too fast, tests/
  /// motion): without it the block is a pure rotation, run in its inverse time. The deviation checks see the block as
  /// it is emitted, so the tip stays within the tolerance.
  void hold_tiny_linear(MotionBlock& b, const MotionBlock& before) const {
    if (b.rapid || m_.interpolation == Interpolation::Tcp || m_.rotary.empty()) return;
    bool turns = false;
    for (std::size_t i = 0; i < m_.rotary.size(); ++i) turns = turns || b.joints.rotary_rad[i] != before.joints.rotary_rad[i];
    if (!turns) return;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(b.joints.xyz_mm[k] - before.joints.xyz_mm[k]) < kTinyLinearShare * o_.tip_tolerance_mm) {
        b.joints.xyz_mm[k] = before.joints.xyz_mm[k];
        b.program.xyz_mm[k] = before.program.xyz_mm[k];
      }
    }
  }

  /// The share of the tip tolerance a rotating feed block's linear joints may be held at the previous block's.
  static constexpr double kTinyLinearShare = 0.4;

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
      d.exceeded = core::Limit::Blocks;
      throw core::LimitExceeded(std::move(d));
    }
    ++out_.stats.motion_blocks;
    out_.items.emplace_back(std::move(b));
  }

  /// Safe positioning to the first pose: up to the safe height, rotaries, X Y at the safe height, down.
  void approach(const ToolPose& pose, int index) {
    Joints hint;
    if (const auto c = aligned_free_rotary(0.0)) hint.rotary_rad[0] = *c;
    const Joints j = solve(pose, hint, index);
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
    MotionBlock up;  // straight up from where the last block ended (also after an arc)
    up.rapid = true;
    up.joints = last_.joints;
    up.program = last_.program;
    up.planned = last_.planned;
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
    const double r = moves_.cl_height_mm;
    const auto planned = [&](double t) { return linear_at(from, f.to, r, t); };
    const double length = ((f.to.tip_mm + r * f.to.axis) - (from.tip_mm + r * from.axis)).norm();
    feed_move(planned, nullptr, f.feed_mm_per_min, length, f.pose_index, core::angle_between(from.axis, f.to.axis), 0.0,
              aligned_free_rotary(last_.joints.rotary_rad[0]));
    pose_ = f.to;
  }

  void handle(const ArcFeed& a) {
    if (!has_last_) approach(a.to, a.pose_index);
    ++out_.stats.arc_moves;
    const ToolPose from = pose_;
    const auto planned = [&](double t) { return arc_at(from, a.centre_mm, a.normal, t * a.angle_rad); };
    const double length = std::abs(a.angle_rad) * (from.tip_mm - a.centre_mm).cross(a.normal).norm();
    if (!arc_block(a, planned, length)) {
      feed_move(planned, nullptr, a.feed_mm_per_min, length, a.pose_index, 0.0, 0.0);
    }
    pose_ = a.to;
  }

  /// Emits the arc as one circular block when the dialect has arcs, the rotaries hold and the arc's plane is a
  /// machine plane (the interpolated block within the tolerances of the plan); false otherwise.
  template <class Planned>
  bool arc_block(const ArcFeed& a, const Planned& planned, double length) {
    if (!m_.dialect.arcs) return false;
    retracted_ = false;
    const Joints start = last_.joints;
    const Joints end = solve(planned(1.0), start, a.pose_index);
    for (std::size_t i = 0; i < m_.rotary.size(); ++i) {
      if (end.rotary_rad[i] != start.rotary_rad[i]) return false;
    }
    // The rotation line in program coordinates: the part-frame line pushed through the (fixed) chain.
    const auto program_point = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
      if (m_.interpolation == Interpolation::Tcp) return p + m_.work_offset_mm;
      return linear_joints(m_, start.rotary_rad, p, o_.tool_length_mm);
    };
    const Eigen::Vector3d centre = program_point(a.centre_mm);
    const Eigen::Vector3d normal = (program_point(a.centre_mm + a.normal) - centre).normalized();
    Eigen::Index k = 0;
    normal.cwiseAbs().maxCoeff(&k);
    ArcBlock arc;
    arc.plane = k == 2 ? ArcPlane::XY : k == 1 ? ArcPlane::ZX : ArcPlane::YZ;
    arc.centre_mm = centre;
    arc.angle_rad = normal[k] > 0.0 ? a.angle_rad : -a.angle_rad;
    MotionBlock b = block(end, planned(1.0), false, a.pose_index);
    b.arc = arc;
    const MotionBlock& b0 = last_;
    if (m_.dialect.arc_centre == "cc") {
      // A Klartext circle lies in the plane of its CC block: its normal coordinate must read the same at both ends.
      const int dec = m_.dialect.decimals_for(static_cast<char>('X' + k));
      if (fmt::format("{:.{}f}", b0.program.xyz_mm[k], dec) != fmt::format("{:.{}f}", b.program.xyz_mm[k], dec)) return false;
    }
    const auto [tip_dev, axis_dev] = deviation(planned, b0, 0.0, b, 1.0);
    if (tip_dev > o_.tip_tolerance_mm || axis_dev > o_.axis_tolerance_rad) return false;
    out_.stats.max_tip_deviation_mm = std::max(out_.stats.max_tip_deviation_mm, tip_dev);
    out_.stats.max_axis_deviation_rad = std::max(out_.stats.max_axis_deviation_rad, axis_dev);
    set_feed(b, b0, a.feed_mm_per_min, length);
    ++out_.stats.arc_blocks;
    out_.stats.chords_replaced += a.chords;
    push(std::move(b));
    return true;
  }

  /// A rotary that leaves the tool axis free: one table rotary along the spindle axis (the IK holds it at
  /// its hint), or none (-1).
  bool has_free_rotary() const {
    return o_.align_free_rotary && m_.rotary.size() == 1 &&
           std::abs(m_.rotary[0].direction.dot(m_.tool_direction)) > 1.0 - 1e-12;
  }

  /// The free rotary's value at the end of the current move, near `current`, that puts the next arc in a
  /// machine plane (its rotation line along X or Y), when the moves after this one reach that arc by screws
  /// and straight feeds; empty otherwise (no free rotary, a rapid or tool change first, an arc line with a Z
  /// component). By the periodicity of a pass every later crest of it is then in the same plane, so within a
  /// pass the value does not change; it does on the link into the next pass.
  std::optional<double> aligned_free_rotary(double current) const {
    if (!has_free_rotary()) return std::nullopt;
    const std::size_t from = static_cast<std::size_t>(move_ + 1);
    if (next_arc_[from] < 0) return std::nullopt;
    const auto& arc = std::get<ArcFeed>(moves_.moves[static_cast<std::size_t>(next_arc_[from])]);
    const double turn = turn_to_arc_[from];
    if (std::hypot(arc.normal.x(), arc.normal.y()) < 1.0 - 1e-9) return std::nullopt;
    double rate = 0.0;
    if (turn != 0.0 && screw_rotary(m_, Joints{}, rate) < 0) return std::nullopt;
    // The machine direction of the arc's line when this move ends at rotary value v.
    const auto heading = [&](double v) {
      const std::array<double, 2> rot{v + rate * turn, 0.0};
      const Eigen::Vector3d d = linear_joints(m_, rot, arc.normal, 0.0) - linear_joints(m_, rot, Eigen::Vector3d::Zero(), 0.0);
      return std::atan2(d.y(), d.x());
    };
    const double h0 = heading(current);
    const double sense = std::remainder(heading(current + 1e-3) - h0, 2.0 * std::numbers::pi) > 0.0 ? 1.0 : -1.0;
    return current - std::remainder(h0, 0.5 * std::numbers::pi) / sense;
  }

  void handle(const ScrewFeed& s) {
    if (!has_last_) approach(s.to, s.pose_index);
    ++out_.stats.screw_moves;
    const ToolPose from = pose_;
    const auto planned = [&](double t) { return screw_at(from, s.pitch_mm_per_rad, t * s.angle_rad); };
    const Eigen::Vector3d c = from.tip_mm + moves_.cl_height_mm * from.axis;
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

  /// A feed move along `planned` (t in [0, 1]). `free_target`: the value the free rotary turns to over the
  /// move (has_free_rotary()).
  template <class Planned>
  void feed_move(const Planned& planned, const ScrewFeed* screw, double feed, double length, int index,
                 double axis_turn_rad, double screw_angle_rad, std::optional<double> free_target = std::nullopt) {
    retracted_ = false;
    const Joints start = last_.joints;
    double rate = 0.0;
    const int k = screw ? screw_rotary(m_, start, rate) : -1;
    const auto hint_at = [&](double t, const Joints& previous) {
      Joints h = previous;
      if (k >= 0) h.rotary_rad[static_cast<std::size_t>(k)] = start.rotary_rad[static_cast<std::size_t>(k)] + rate * screw_angle_rad * t;
      if (free_target) h.rotary_rad[0] = start.rotary_rad[0] + (*free_target - start.rotary_rad[0]) * t;
      return h;
    };
    // March along the move to follow the IK branch continuously to its end.
    const int march = std::max({1, static_cast<int>(std::ceil(axis_turn_rad / (5.0 * core::degree))),
                                static_cast<int>(std::ceil(std::abs(screw_angle_rad) / (10.0 * core::degree)))});
    Joints end = start;
    for (int i = 1; i <= march; ++i) {
      const double t = static_cast<double>(i) / march;
      end = solve(planned(t), hint_at(t, end), index);
    }
    MotionBlock b0 = last_;
    MotionBlock b1 = block(end, planned(1.0), false, index);
    hold_tiny_linear(b1, b0);
    piece(planned, hint_at, b0, 0.0, b1, 1.0, 0, feed, length, index);
  }

  /// The largest sampled tip and axis deviation [mm, rad] of the controller's interpolation from b0 to b1 from
  /// the plan between its parameters t0 and t1.
  template <class Planned>
  std::pair<double, double> deviation(const Planned& planned, const MotionBlock& b0, double t0, const MotionBlock& b1,
                                      double t1) const {
    double tip_dev = 0.0;
    double axis_dev = 0.0;
    const int n = std::max(o_.samples_per_block, 1);
    for (int i = 1; i <= n + 1; ++i) {
      const double s = static_cast<double>(i) / (n + 1);
      const ToolPose got = interpolate(m_, b0, b1, s, o_.tool_length_mm);
      const ToolPose want = planned(t0 + s * (t1 - t0));
      tip_dev = std::max(tip_dev, (got.tip_mm - want.tip_mm).norm());
      axis_dev = std::max(axis_dev, core::angle_between(got.axis, want.axis));
    }
    return {tip_dev, axis_dev};
  }

  template <class Planned, class Hint>
  void piece(const Planned& planned, const Hint& hint_at, const MotionBlock& b0, double t0, const MotionBlock& b1,
             double t1, int depth, double feed, double length, int index) {
    const auto [tip_dev, axis_dev] = deviation(planned, b0, t0, b1, t1);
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
      MotionBlock bm = block(jm, planned(tm), false, -1);
      hold_tiny_linear(bm, b0);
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
  std::vector<int> next_arc_;        // per move: the next arc reached by screws and straight feeds, or -1
  std::vector<double> turn_to_arc_;  // per move: the screws' turn from it to that arc [rad]
};

}  // namespace

Eigen::Vector3d plane_normal(ArcPlane plane) {
  switch (plane) {
    case ArcPlane::XY: return Eigen::Vector3d::UnitZ();
    case ArcPlane::ZX: return Eigen::Vector3d::UnitY();
    case ArcPlane::YZ: return Eigen::Vector3d::UnitX();
  }
  return Eigen::Vector3d::UnitZ();
}

ToolPose interpolate(const Machine& m, const MotionBlock& from, const MotionBlock& to, double t, double tool_length_mm) {
  Joints j = lerp(from.joints, to.joints, t);
  Eigen::Vector3d xyz = (1.0 - t) * from.program.xyz_mm + t * to.program.xyz_mm;
  if (to.arc) {
    // The controller's circle: the start turned about the plane's normal axis, the normal coordinate linear.
    const Eigen::Vector3d n = plane_normal(to.arc->plane);
    const Eigen::Vector3d c = to.arc->centre_mm;
    const Eigen::Vector3d r0 = from.program.xyz_mm - c;
    const Eigen::Vector3d in_plane = Eigen::AngleAxisd(t * to.arc->angle_rad, n) * (r0 - r0.dot(n) * n);
    xyz = c + in_plane + n * ((1.0 - t) * r0.dot(n) + t * (to.program.xyz_mm - c).dot(n));
    if (m.interpolation == Interpolation::Joint) j.xyz_mm = xyz;
  }
  if (m.interpolation == Interpolation::Joint) return forward(m, j, tool_length_mm);
  ToolPose p;
  p.tip_mm = xyz - m.work_offset_mm;
  p.axis = forward_axis(m, j.rotary_rad);
  return p;
}

MachineProgram make_program(const MoveList& moves, const Machine& machine, const ProgramOptions& options) {
  return Builder(moves, machine, options).run();
}

}  // namespace helicam::post
