#include "helicam/collision/check_toolpath.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "helicam/core/frames.hpp"
#include "helicam/core/parallel.hpp"
#include "helicam/core/unbounded.hpp"

#include "evaluator.hpp"
#include "period_proof.hpp"

namespace helicam::collision {

namespace {

using core::problem;

using toolpath::Pose;
using toolpath::ToolPart;
using Vec = Eigen::Vector3d;

constexpr std::size_t kBodies = 5;
std::size_t slot(ToolPart p) { return static_cast<std::size_t>(p); }

/// Keeps the smaller clearance.
void merge(BodyClearance& into, const BodyClearance& c, std::size_t pose, bool on_move, double parameter) {
  if (c.min_clearance_mm < into.min_clearance_mm) {
    into.min_clearance_mm = c.min_clearance_mm;
    into.measured = c.measured;
    into.pose = pose;
    into.on_move = on_move;
    into.move_parameter = parameter;
  }
}

double axis_angle(const Vec& a, const Vec& b) { return std::acos(std::clamp(a.dot(b), -1.0, 1.0)); }

}  // namespace

std::vector<core::Diagnostic> validate(const CheckOptions& o) {
  std::vector<core::Diagnostic> out;
  if (!(o.gouge_tolerance_mm > 0.0) || !std::isfinite(o.gouge_tolerance_mm)) {
    out.push_back(problem("gouge_tolerance_mm", o.gouge_tolerance_mm, "must be a finite length > 0 [mm]"));
  }
  if (!(o.clearance_mm >= 0.0) || !std::isfinite(o.clearance_mm)) {
    out.push_back(problem("clearance_mm", o.clearance_mm, "must be a finite length >= 0 [mm]"));
  }
  if (!(o.motion_miss_mm > 0.0) || !std::isfinite(o.motion_miss_mm)) {
    out.push_back(problem("motion_miss_mm", o.motion_miss_mm, "must be a finite length > 0 [mm]"));
  }
  if (!(o.body_motion_miss_mm > 0.0) || !std::isfinite(o.body_motion_miss_mm)) {
    out.push_back(problem("body_motion_miss_mm", o.body_motion_miss_mm, "must be a finite length > 0 [mm]"));
  }
  if (!(o.stock_to_leave_mm >= 0.0) || !std::isfinite(o.stock_to_leave_mm)) {
    out.push_back(problem("stock_to_leave_mm", o.stock_to_leave_mm, "must be a finite length >= 0 [mm]"));
  }
  if (!(o.cone_step_mm > 0.0) || !std::isfinite(o.cone_step_mm)) {
    out.push_back(problem("cone_step_mm", o.cone_step_mm, "must be a finite length > 0 [mm]"));
  }
  if (!(o.clearance_report_range_mm >= 0.0) || !std::isfinite(o.clearance_report_range_mm)) {
    out.push_back(problem("clearance_report_range_mm", o.clearance_report_range_mm, "must be a finite length >= 0 [mm]"));
  }
  return out;
}

double end_sample_spacing_mm(const toolpath::Tool& tool, const CheckOptions& o) {
  const double m = o.motion_miss_mm;
  if (tool.shape != toolpath::ToolShape::Ball) return 2.0 * m;
  const double reach = std::max(tool.radius_mm - o.gouge_tolerance_mm, 0.5 * m);
  return 2.0 * std::sqrt(std::max(m * (2.0 * reach - m), m * m));
}

namespace detail {

Evaluator::Evaluator(const GougeChecker& checker, const toolpath::Tool& tool, const CheckOptions& options)
    : checker_(&checker), options_(options) {
  std::vector<core::Diagnostic> problems = validate(options);
  for (core::Diagnostic d : toolpath::validate(tool)) {
    d.key = "tool." + d.key;
    problems.push_back(std::move(d));
  }
  if (!problems.empty()) throw core::InvalidInput(problems);
  tool_ = toolpath::grown_tool(tool, options.stock_to_leave_mm);
  ball_ = tool_.shape == toolpath::ToolShape::Ball;
  radius_ = tool_.radius_mm;
  corner_ = toolpath::corner_radius_of(tool_);
  pieces_ = body_pieces(tool_, options.cone_step_mm, options.clearance_mm + options.clearance_report_range_mm);
  bodies_.push_back(ToolPart::End);
  for (const BodyPiece& p : pieces_) {
    if (std::find(bodies_.begin(), bodies_.end(), p.part) == bodies_.end()) bodies_.push_back(p.part);
    lever_ = std::max(lever_, p.z_end_mm - corner_);
  }
}

void Evaluator::check_vertical(const Pose& pose, std::size_t index) const {
  const Vec a = pose.axis.normalized();
  if (ball_ || toolpath::along_part_axis(a)) return;
  throw core::InvalidInput({problem(
      "tool.shape", static_cast<double>(index),
      fmt::format("a {} end is checked with its axis along the part axis (+z, 4-axis); pose {} has the axis ({}, {}, {}): "
                  "use a ball end mill for tilted tool axes",
                  toolpath::shape_name(tool_.shape), index, a.x(), a.y(), a.z()))});
}

/// A flat or bull end (axis +z) at the pose against the part: the drop of the tool at the CL point's (x, y) is the
/// lowest CL height at which the end and the cylinder above it hold no material (the part is its upper faces over a
/// solid body: toolpath/drop_cutter.hpp), so the pose is that far too deep, measured along the axis.
std::optional<toolpath::DropContact> Evaluator::drop(const Pose& pose) const {
  return toolpath::drop_cutter(checker_->part(), pose.center_mm.x(), pose.center_mm.y(), tool_);
}

PositionCheck Evaluator::evaluate(const Pose& pose) const {
  const GougeChecker& ck = *checker_;
  const double tol = options_.gouge_tolerance_mm;
  const double range = options_.clearance_report_range_mm;
  const double eps = ck.mesh_deviation_mm();
  const bool obstacles = ck.obstacle_count() > 0;

  std::array<BodyClearance, kBodies> part_c;
  std::array<BodyClearance, kBodies> obst_c;
  std::array<std::optional<GougeEvent>, kBodies> part_e;
  std::array<std::optional<GougeEvent>, kBodies> obst_e;
  for (std::size_t i = 0; i < kBodies; ++i) {
    part_c[i].body = obst_c[i].body = static_cast<ToolPart>(i);
  }
  const auto keep = [](std::optional<GougeEvent>& slot_event, const GougeEvent& e) {
    if (!slot_event || e.depth_mm > slot_event->depth_mm) slot_event = e;
  };

  // Ball: exact distance of the centre to the part. At its own contact the distance is R, not less.
  const Vec& c = pose.center_mm;
  if (!ball_) {
    BodyClearance& bc = part_c[slot(ToolPart::End)];
    bc.min_clearance_mm = range;
    if (const std::optional<toolpath::DropContact> d = drop(pose)) {
      const double clearance = c.z() - d->center_mm.z();  // along the axis
      if (clearance <= range) {
        bc.measured = true;
        bc.min_clearance_mm = clearance;
      }
      if (-clearance > tol) {
        GougeEvent e;
        e.kind = EventKind::Gouge;
        e.body = ToolPart::End;
        e.face = mesh::FaceRef{mesh::FaceKind::Flank, d->flank};
        e.depth_mm = -clearance;
        e.location_mm = d->contact_mm;
        e.tool_point_mm = c;
        keep(part_e[slot(ToolPart::End)], e);
      }
    }
  }
  if (ball_) {
    PartDistance d = ck.distance_to_part(c, radius_ + range);
    if (!d.found && ck.inside_part(c)) d = ck.distance_to_part(c);
    BodyClearance& bc = part_c[slot(ToolPart::End)];
    if (d.found) {
      const double clearance = d.signed_distance_mm - radius_;
      bc.measured = true;
      bc.min_clearance_mm = clearance;
      if (-clearance > tol) {
        GougeEvent e;
        e.kind = EventKind::Gouge;
        e.body = ToolPart::End;
        e.face = d.face;
        e.depth_mm = -clearance;
        e.location_mm = d.point_mm;
        e.tool_point_mm = c;
        keep(part_e[slot(ToolPart::End)], e);
      }
    } else {
      bc.min_clearance_mm = range;
    }
  }
  // Obstacles: the end lies within the sphere of radius R about the CL point (the ball itself; a flat or bull end's
  // disc of radius R - r grown by r), which keeps the clearance.
  {
    if (obstacles) {
      const double need = radius_ + options_.clearance_mm;
      const SegmentDistance s = ck.segment_distance_to_obstacles(c, c, need + range);
      BodyClearance& oc = obst_c[slot(ToolPart::End)];
      oc.min_clearance_mm = s.found ? s.distance_mm - radius_ : options_.clearance_mm + range;
      oc.measured = s.found;
      if (s.found && s.distance_mm < need) {
        GougeEvent e;
        e.kind = EventKind::Collision;
        e.body = ToolPart::End;
        e.obstacle = ck.obstacle_label(s.obstacle);
        e.depth_mm = radius_ - s.distance_mm;
        e.required_clearance_mm = options_.clearance_mm;
        e.location_mm = s.mesh_point_mm;
        e.tool_point_mm = s.segment_point_mm;
        keep(obst_e[slot(ToolPart::End)], e);
      }
    }
  }

  if (options_.check_bodies) {
    for (const BodyPiece& p : pieces_) {
      if (p.cutting && !ball_) continue;  // in the drop: the cylinder of radius R above a flat or bull end
      const Vec a = piece_point(pose, corner_, p.z_begin_mm);
      const Vec b = piece_point(pose, corner_, p.z_end_mm);
      const std::size_t k = slot(p.part);
      // Against the part (mesh): the flute with the gouge tolerance, the others with the clearance; both
      // made safe against the mesh deviation eps (the exact surface lies within eps of the mesh).
      const double need = p.cutting ? -tol : options_.clearance_mm;
      const SegmentDistance s = ck.segment_distance_to_part(a, b, p.radius_mm + eps + std::max(need, 0.0) + range,
                                                             p.extend_below_mm, p.extend_above_mm);
      if (s.found) {
        const double clearance = p.cutting ? s.distance_mm + eps - p.radius_mm : s.distance_mm - eps - p.radius_mm;
        if (clearance < part_c[k].min_clearance_mm) {
          part_c[k].min_clearance_mm = clearance;
          part_c[k].measured = true;
        }
        if (clearance < need) {
          GougeEvent e;
          e.kind = p.cutting ? EventKind::Gouge : EventKind::Collision;
          e.body = p.part;
          e.holder_index = p.holder_index;
          e.face = s.face;
          e.depth_mm = -clearance;
          e.required_clearance_mm = p.cutting ? 0.0 : options_.clearance_mm;
          e.location_mm = s.mesh_point_mm;
          e.tool_point_mm = s.segment_point_mm;
          keep(part_e[k], e);
        }
      } else if (!part_c[k].measured) {
        part_c[k].min_clearance_mm = std::min(part_c[k].min_clearance_mm, std::max(need, 0.0) + range);
      }
      if (obstacles) {
        const double o_need = options_.clearance_mm;
        const SegmentDistance so = ck.segment_distance_to_obstacles(a, b, p.radius_mm + o_need + range,
                                                                     p.extend_below_mm, p.extend_above_mm);
        if (so.found) {
          const double clearance = so.distance_mm - p.radius_mm;
          if (clearance < obst_c[k].min_clearance_mm) {
            obst_c[k].min_clearance_mm = clearance;
            obst_c[k].measured = true;
          }
          if (clearance < o_need) {
            GougeEvent e;
            e.kind = EventKind::Collision;
            e.body = p.part;
            e.holder_index = p.holder_index;
            e.obstacle = ck.obstacle_label(so.obstacle);
            e.depth_mm = -clearance;
            e.required_clearance_mm = o_need;
            e.location_mm = so.mesh_point_mm;
            e.tool_point_mm = so.segment_point_mm;
            keep(obst_e[k], e);
          }
        } else if (!obst_c[k].measured) {
          obst_c[k].min_clearance_mm = std::min(obst_c[k].min_clearance_mm, o_need + range);
        }
      }
    }
  }

  PositionCheck out;
  for (const ToolPart body : bodies_) {
    const std::size_t k = slot(body);
    if (body != ToolPart::End && !options_.check_bodies) continue;
    if (part_e[k]) out.events.push_back(*part_e[k]);
    if (obst_e[k]) out.events.push_back(*obst_e[k]);
    out.part_clearance.push_back(part_c[k]);
    if (obstacles) out.obstacle_clearance.push_back(obst_c[k]);
  }
  return out;
}

bool Evaluator::clear(const Pose& pose) const {
  const GougeChecker& ck = *checker_;
  const double tol = options_.gouge_tolerance_mm;
  const double eps = ck.mesh_deviation_mm();
  const Vec& c = pose.center_mm;
  if (ball_) {
    const PartDistance d = ck.distance_to_part(c, radius_ - tol);
    if (d.found || ck.inside_part(c)) return false;
  } else if (const std::optional<toolpath::DropContact> d = drop(pose); d && d->center_mm.z() - c.z() > tol) {
    return false;
  }
  if (ck.segment_near_obstacles(c, c, radius_ + options_.clearance_mm)) return false;
  if (!options_.check_bodies) return true;
  for (const BodyPiece& p : pieces_) {
    if (p.cutting && !ball_) continue;
    const Vec a = piece_point(pose, corner_, p.z_begin_mm);
    const Vec b = piece_point(pose, corner_, p.z_end_mm);
    const double reach = p.cutting ? p.radius_mm - eps - tol : p.radius_mm + eps + options_.clearance_mm;
    if (ck.segment_near_part(a, b, reach, p.extend_below_mm, p.extend_above_mm)) return false;
    if (ck.segment_near_obstacles(a, b, p.radius_mm + options_.clearance_mm, p.extend_below_mm, p.extend_above_mm)) {
      return false;
    }
  }
  return true;
}

double Evaluator::body_clearance(const Pose& pose) const {
  const GougeChecker& ck = *checker_;
  const double eps = ck.mesh_deviation_mm();
  const double cap = options_.clearance_mm + options_.clearance_report_range_mm;
  double best = cap;
  const Vec& c = pose.center_mm;
  if (ck.obstacle_count() > 0) {
    const SegmentDistance s = ck.segment_distance_to_obstacles(c, c, radius_ + best);
    if (s.found) best = std::min(best, s.distance_mm - radius_);
  }
  for (const BodyPiece& p : pieces_) {
    const Vec a = piece_point(pose, corner_, p.z_begin_mm);
    const Vec b = piece_point(pose, corner_, p.z_end_mm);
    if (!p.cutting) {
      const SegmentDistance s = ck.segment_distance_to_part(a, b, p.radius_mm + eps + std::max(best, 0.0),
                                                            p.extend_below_mm, p.extend_above_mm);
      if (s.found) best = std::min(best, s.distance_mm - eps - p.radius_mm);
    }
    if (ck.obstacle_count() > 0) {
      const SegmentDistance s = ck.segment_distance_to_obstacles(a, b, p.radius_mm + std::max(best, 0.0),
                                                                 p.extend_below_mm, p.extend_above_mm);
      if (s.found) best = std::min(best, s.distance_mm - p.radius_mm);
    }
  }
  return best;
}

}  // namespace detail

/// Motion samples checked between two polls of the stop flag: a few milliseconds of work.
constexpr std::size_t kSamplesBetweenStopChecks = 256;

PositionCheck check_pose(const GougeChecker& checker, const Pose& pose, const toolpath::Tool& tool,
                         const CheckOptions& options) {
  const detail::Evaluator ev(checker, tool, options);
  ev.check_vertical(pose, 0);
  return ev.evaluate(pose);
}

namespace {

// Clearances per body: the smallest, first occurrence in path order (strict <), so a parallel check that
// merges per-pose and per-move partial results in order gives the same report as a sequential one.
struct Clearances {
  std::vector<BodyClearance> part, obstacle;
  void absorb(const PositionCheck& pc, std::size_t pose, bool on_move, double t) {
    if (part.empty()) {
      part = pc.part_clearance;
      obstacle = pc.obstacle_clearance;
      for (auto& c : part) c.min_clearance_mm = core::unbounded;
      for (auto& c : obstacle) c.min_clearance_mm = core::unbounded;
    }
    for (std::size_t i = 0; i < pc.part_clearance.size(); ++i) merge(part[i], pc.part_clearance[i], pose, on_move, t);
    for (std::size_t i = 0; i < pc.obstacle_clearance.size(); ++i) {
      merge(obstacle[i], pc.obstacle_clearance[i], pose, on_move, t);
    }
  }
  void absorb(const Clearances& other) {
    if (other.part.empty()) return;
    if (part.empty()) {
      *this = other;
      return;
    }
    for (std::size_t i = 0; i < other.part.size(); ++i) {
      const BodyClearance& c = other.part[i];
      merge(part[i], c, c.pose, c.on_move, c.move_parameter);
    }
    for (std::size_t i = 0; i < other.obstacle.size(); ++i) {
      const BodyClearance& c = other.obstacle[i];
      merge(obstacle[i], c, c.pose, c.on_move, c.move_parameter);
    }
  }
  /// The same clearances found on move i (a copy proved by symmetry).
  void move_to(std::size_t i) {
    for (auto& c : part) c.pose = i;
    for (auto& c : obstacle) c.pose = i;
  }
};

struct MoveCheck {
  std::vector<GougeEvent> worst;  ///< one per body and target over the move
  Clearances clearances;
  std::size_t samples = 0;
};

/// Whether every measured clearance clears what would make it an event by at least margin_mm: the ball and
/// the flute may reach gouge_tolerance_mm into the part, the other bodies must keep clearance_mm, every body
/// keeps clearance_mm to the obstacles.
bool clear_by(const std::vector<BodyClearance>& part, const std::vector<BodyClearance>& obstacle,
              const CheckOptions& o, double margin_mm) {
  for (const BodyClearance& c : part) {
    const bool cutting = c.body == ToolPart::End || c.body == ToolPart::Flute;
    const double threshold = cutting ? -o.gouge_tolerance_mm : o.clearance_mm;
    if (c.measured && !(c.min_clearance_mm >= threshold + margin_mm)) return false;
  }
  for (const BodyClearance& c : obstacle) {
    if (c.measured && !(c.min_clearance_mm >= o.clearance_mm + margin_mm)) return false;
  }
  return true;
}
bool clear_by(const PositionCheck& pc, const CheckOptions& o, double margin_mm) {
  return pc.events.empty() && clear_by(pc.part_clearance, pc.obstacle_clearance, o, margin_mm);
}

/// Sub-steps of move i: the ball centre at most s_ball and every body point at most s_body between samples.
int move_steps(const toolpath::Toolpath& path, std::size_t i, const detail::Evaluator& ev, double s_ball, double s_body) {
  const Pose& a = path.poses[i];
  const Pose& b = path.poses[i + 1];
  const bool bodies = ev.options().check_bodies;
  double n = 0.0;
  if (const auto* screw = std::get_if<toolpath::ScrewMove>(&path.moves[i])) {
    const double rho = std::hypot(a.center_mm.x(), a.center_mm.y());
    const double p = screw->pitch_mm_per_rad;
    const double du = std::abs(screw->angle_rad);
    n = std::ceil(du * std::hypot(rho + ev.end_reach_mm(), p) / s_ball);
    if (bodies) n = std::max(n, std::ceil(du * std::hypot(rho + ev.lever_mm(), p) / s_body));
  } else {
    const double length = (b.center_mm - a.center_mm).norm();
    const double turn = axis_angle(a.axis, b.axis);
    n = std::ceil((length + ev.end_reach_mm() * turn) / s_ball);
    if (bodies) n = std::max(n, std::ceil((length + ev.lever_mm() * turn) / s_body));
  }
  return static_cast<int>(std::clamp(n, 1.0, 1e7));
}

/// The motion samples of move i, strictly between its poses (linear moves interpolate the axis on the great
/// circle, screws are exact).
std::vector<Pose> move_samples(const toolpath::Toolpath& path, std::size_t i, int steps) {
  const Pose& a = path.poses[i];
  const Pose& b = path.poses[i + 1];
  std::vector<Pose> samples;
  if (const auto* screw = std::get_if<toolpath::ScrewMove>(&path.moves[i])) {
    samples = toolpath::sample_screw(a, *screw, steps);
    samples.pop_back();  // the end pose, checked as a pose
  } else {
    for (int k = 1; k < steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      Pose q = a;
      q.center_mm = (1.0 - t) * a.center_mm + t * b.center_mm;
      q.axis = core::slerp(a.axis, b.axis, t);
      samples.push_back(q);
    }
  }
  return samples;
}

}  // namespace

namespace {

/// What the pose and move phases of one check share.
struct CheckContext {
  const toolpath::Toolpath& path;
  const detail::Evaluator& ev;
  const CheckOptions& options;
  const core::Execution& execution;
  const detail::PeriodProof& symmetry;
  double s_ball = 0.0;  ///< largest ball-centre step between motion samples [mm]
  double s_body = 0.0;  ///< largest body-point step between motion samples [mm]
};

/// Every pose: the representatives fully, then the copies whose representative is clear by the proof's
/// margin; the others (and every pose without a representative) fully. Events and clearances go to report.
void check_poses(const CheckContext& c, GougeReport& report, Clearances& clearances) {
  const toolpath::Toolpath& path = c.path;
  const std::size_t n_poses = path.poses.size();
  const double margin = c.symmetry.margin_mm();
  const std::vector<detail::Proof> pose_proofs = c.symmetry.pose_proofs(path);
  std::vector<PositionCheck> at_poses(n_poses);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < n_poses; ++i) {
    if (!pose_proofs[i].proved()) todo.push_back(i);
  }
  const auto check_todo = [&] {
    core::parallel_for(todo.size(), c.execution, [&](std::size_t k) {
      at_poses[todo[k]] = c.ev.evaluate(path.poses[todo[k]]);
      c.execution.add_done(1);
    });
    todo.clear();
  };
  check_todo();
  for (std::size_t i = 0; i < n_poses; ++i) {
    if (!pose_proofs[i].proved()) continue;
    const PositionCheck& rep = at_poses[pose_proofs[i].representative];
    if (clear_by(rep, c.options, margin)) {
      at_poses[i] = rep;
      ++report.poses_by_symmetry;
      c.execution.add_done(1);
    } else {
      todo.push_back(i);
    }
  }
  check_todo();
  for (std::size_t i = 0; i < n_poses; ++i) {
    PositionCheck& pc = at_poses[i];
    ++report.poses_checked;
    clearances.absorb(pc, i, false, 0.0);
    for (GougeEvent& e : pc.events) {
      e.pose = i;
      report.events.push_back(std::move(e));
    }
  }
}

/// The motion samples of move i, checked: the worst event per body and target, the clearances, the count.
void check_move(const CheckContext& c, std::size_t i, MoveCheck& out) {
  const std::vector<Pose> samples = move_samples(c.path, i, move_steps(c.path, i, c.ev, c.s_ball, c.s_body));
  const double n_steps = static_cast<double>(samples.size() + 1);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (k % kSamplesBetweenStopChecks == 0) c.execution.check_stop();  // one move may hold millions of samples
    const double t = static_cast<double>(k + 1) / n_steps;
    PositionCheck pc = c.ev.evaluate(samples[k]);
    ++out.samples;
    out.clearances.absorb(pc, i, true, t);
    for (GougeEvent& e : pc.events) {
      e.pose = i;
      e.on_move = true;
      e.move_parameter = t;
      auto same = std::find_if(out.worst.begin(), out.worst.end(), [&](const GougeEvent& w) {
        return w.body == e.body && w.obstacle == e.obstacle;
      });
      if (same == out.worst.end()) {
        out.worst.push_back(std::move(e));
      } else if (e.depth_mm > same->depth_mm) {
        *same = std::move(e);
      }
    }
  }
}

/// Every move between poses, as check_poses does the poses: the representatives fully, then the copies whose
/// representative has no event and clears by the margin, the rest fully.
void check_moves(const CheckContext& c, std::size_t n_moves, GougeReport& report, Clearances& clearances) {
  const toolpath::Toolpath& path = c.path;
  const double margin = c.symmetry.margin_mm();
  const std::vector<detail::Proof> move_proofs =
      c.symmetry.move_proofs(path, [&](std::size_t i) { return move_steps(path, i, c.ev, c.s_ball, c.s_body); });
  std::vector<MoveCheck> moves(n_moves);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < n_moves; ++i) {
    if (!move_proofs[i].proved()) todo.push_back(i);
  }
  const auto check_todo = [&] {
    core::parallel_for(todo.size(), c.execution, [&](std::size_t k) {
      check_move(c, todo[k], moves[todo[k]]);
      c.execution.add_done(1);
    }, 16);
    todo.clear();
  };
  check_todo();
  for (std::size_t i = 0; i < n_moves; ++i) {
    if (!move_proofs[i].proved()) continue;
    const MoveCheck& rep = moves[move_proofs[i].representative];
    if (rep.worst.empty() && clear_by(rep.clearances.part, rep.clearances.obstacle, c.options, margin)) {
      moves[i] = rep;
      moves[i].clearances.move_to(i);
      ++report.moves_by_symmetry;
      c.execution.add_done(1);
    } else {
      todo.push_back(i);
    }
  }
  check_todo();
  for (MoveCheck& m : moves) {
    report.motion_samples_checked += m.samples;
    clearances.absorb(m.clearances);
    for (GougeEvent& e : m.worst) report.events.push_back(std::move(e));
  }
}

}  // namespace

GougeReport check_toolpath(const GougeChecker& checker, const toolpath::Toolpath& path, const toolpath::Tool& tool,
                           const CheckOptions& options, const core::Execution& execution) {
  const detail::Evaluator ev(checker, tool, options);
  if (path.ball_radius_mm > 0.0 && std::abs(path.ball_radius_mm - tool.radius_mm) > 1e-9) {
    throw core::InvalidInput({problem("tool.radius_mm", tool.radius_mm,
                                      fmt::format("the toolpath was planned for a ball of radius {} mm", path.ball_radius_mm))});
  }
  if (!path.poses.empty() && path.moves.size() + 1 != path.poses.size()) {
    throw core::InvalidInput({problem("path.moves", static_cast<double>(path.moves.size()),
                                      fmt::format("a path of {} poses needs {} moves", path.poses.size(), path.poses.size() - 1))});
  }

  for (std::size_t i = 0; i < path.poses.size(); ++i) ev.check_vertical(path.poses[i], i);

  GougeReport report;
  const double s_ball = end_sample_spacing_mm(ev.tool(), options);
  const double s_body = 2.0 * options.body_motion_miss_mm;
  report.ball_sample_spacing_mm = s_ball;
  report.body_sample_step_mm = options.check_bodies ? s_body : 0.0;
  const std::size_t n_poses = path.poses.size();
  const std::size_t n_moves = options.check_motion && n_poses > 1 ? n_poses - 1 : 0;
  const detail::PeriodProof symmetry(checker, ev.lever_mm(), options.prove_by_symmetry);

  Clearances clearances;

  execution.add_total(n_poses + n_moves);
  const CheckContext context{path, ev, options, execution, symmetry, s_ball, s_body};
  check_poses(context, report, clearances);
  if (n_moves > 0) check_moves(context, n_moves, report, clearances);

  for (const GougeEvent& e : report.events) {
    auto& worst = e.kind == EventKind::Gouge ? report.worst_gouge : report.worst_collision;
    if (!worst || e.depth_mm > worst->depth_mm) worst = e;
  }
  report.part_clearance = std::move(clearances.part);
  report.obstacle_clearance = std::move(clearances.obstacle);
  return report;
}

}  // namespace helicam::collision
