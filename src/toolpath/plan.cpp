#include "helicam/toolpath/plan.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "helicam/core/frames.hpp"
#include "helicam/core/unbounded.hpp"

namespace helicam::toolpath {

namespace {

using core::problem;
const auto num = core::format_number;

using surface::PartFaces;

/// The problem of a path that would hold more than max_poses poses.
core::Diagnostic too_many_poses(std::size_t max_poses, const std::string& why) {
  core::Diagnostic d = problem("max_poses", static_cast<double>(max_poses),
                               "the toolpath would hold more poses than this (" + why +
                                   "); coarsen scallop_mm, chord_tolerance_mm or max_axis_step_deg, narrow "
                                   "r_min_mm..r_max_mm, or raise the limit");
  d.exceeded = core::Limit::Poses;
  return d;
}

/// Splits screws whose axis turns more than max_step and refines crest pivots (same contact point) whose
/// axis or normal steps exceed it; returns the number of other moves that still exceed it. Stops, returning
/// -1, as soon as the chain would hold more than `budget` poses.
int bound_axis_steps(PassChain& c, double max_step, double R, std::size_t budget) {
  std::vector<Pose> poses{c.poses.front()};
  std::vector<Move> moves;
  int over = 0;
  for (std::size_t i = 0; i < c.moves.size(); ++i) {
    const Pose& a = c.poses[i];
    const Pose& b = c.poses[i + 1];
    // Poses still free once every remaining move has its end pose.
    const std::size_t needed = poses.size() + (c.moves.size() - i);
    if (needed > budget) return -1;
    const double spare = static_cast<double>(budget - needed);
    if (const auto* s = std::get_if<ScrewMove>(&c.moves[i])) {
      const int n = screw_substeps(a, *s, core::unbounded, max_step);
      if (n - 1 > spare) return -1;
      const ScrewMove piece{s->angle_rad / n, s->pitch_mm_per_rad};
      for (int k = 1; k < n; ++k) {
        moves.emplace_back(piece);
        poses.push_back(screw_pose(a, piece, piece.angle_rad * k));
      }
      moves.emplace_back(piece);
      poses.push_back(b);
      continue;
    }
    const double step = core::angle_between(a.axis, b.axis);
    const bool pivot = (a.contact_mm - b.contact_mm).norm() < 1e-12 && a.flank >= 0;
    if (step > max_step && pivot) {
      const double pieces = std::ceil(step / max_step);
      if (pieces - 1.0 > spare) return -1;
      const int n = static_cast<int>(pieces);
      const Eigen::Vector3d m1 = (a.center_mm - a.contact_mm) / R;
      const Eigen::Vector3d m2 = (b.center_mm - b.contact_mm) / R;
      const double g = core::angle_between(m1, m2);
      const double ga = core::angle_between(a.axis, b.axis);
      for (int k = 1; k < n; ++k) {
        const double t = static_cast<double>(k) / n;
        Pose p = a;
        p.flags |= kFlagCrestPivot;
        const Eigen::Vector3d m = g < 1e-12 ? m1 : ((std::sin((1 - t) * g) * m1 + std::sin(t * g) * m2) / std::sin(g)).normalized();
        p.center_mm = a.contact_mm + R * m;
        p.axis = ga < 1e-12 ? a.axis
                            : ((std::sin((1 - t) * ga) * a.axis + std::sin(t * ga) * b.axis) / std::sin(ga)).normalized();
        moves.emplace_back(LinearMove{});
        poses.push_back(p);
      }
    } else if (step > max_step) {
      ++over;
    }
    moves.emplace_back(LinearMove{});
    poses.push_back(b);
  }
  c.poses = std::move(poses);
  c.moves = std::move(moves);
  return over;
}

/// The passes of plan_finishing, built and given their tool axes within the options' pose budget. Every pass holds
/// at least two poses: a band that needs more passes than the budget allows is refused before any is built, and
/// the chains built are counted as they come. A step returns false when the budget is exceeded, its problem (keyed
/// "max_poses") added to the result.
class PassBuilder {
 public:
  PassBuilder(const PartFaces& part, const PlanOptions& o, double R, double tol, double stepover, PlanResult& res,
              const core::Execution& execution)
      : part_(part), o_(o), R_(R), tol_(tol), s_(stepover), res_(res), execution_(execution),
        r0_(o.r_min_mm.value_or(part.r_inner_mm)), r1_(o.r_max_mm.value_or(part.r_outer_mm)),
        zigzag_(o.ordering == Ordering::ZigZag), budget_(static_cast<double>(o.max_poses)) {}

  std::vector<PassChain> chains;

  /// Passes at constant contact radius: whole turns round a full-turn part every flank of which is reachable
  /// everywhere, otherwise pieces on each selected flank.
  bool helix(const std::vector<int>& flanks) {
    const double passes = std::ceil((r1_ - r0_) / s_) + 1.0;
    if (2.0 * passes > budget_) {
      return over_budget(num(passes) + " helix passes at a stepover of " + num(s_) + " mm");
    }
    const std::vector<double> radii = even_steps(r0_, r1_, s_);
    bool whole = o_.flanks == FlankSelection::All && part_.full_turn;
    for (std::size_t k = 0; whole && k < res_.reach.flanks.size(); ++k) whole = res_.reach.flanks[k].reachable_everywhere;
    if (whole) {
      for (std::size_t i = 0; i < radii.size(); ++i) {
        PassChain c = helix_pass_whole_face(part_, radii[i], R_, tol_);
        if (beyond_budget(c)) return over_budget("more than the limit after " + std::to_string(i + 1) + " passes");
        if (c.poses.empty()) continue;
        if (zigzag_ && i % 2 == 1) reverse_chain(c.poses, c.moves);
        chains.push_back(std::move(c));
      }
      return true;
    }
    for (const int k : flanks) {
      int count = 0;
      for (const double r : radii) {
        PassChain c = helix_pass_on_flank(part_, k, r, R_);
        if (beyond_budget(c)) return over_budget("more than the limit after " + std::to_string(chains.size()) + " passes");
        if (c.poses.empty()) continue;
        if (zigzag_ && count % 2 == 1) reverse_chain(c.poses, c.moves);
        ++count;
        chains.push_back(std::move(c));
      }
    }
    return true;
  }

  /// Passes at constant angle over the angular band of each selected flank reachable at every radius.
  bool radial(const std::vector<int>& flanks) {
    const std::vector<EdgeFlanks> edges = flank_edges(part_);
    for (const int k : flanks) {
      double lo = -core::unbounded;
      double hi = core::unbounded;
      for (int i = 0; i <= kBandSamples; ++i) {
        const FlankBand b = flank_band(part_, edges, k, r0_ + (r1_ - r0_) * i / static_cast<double>(kBandSamples), R_);
        lo = std::max(lo, b.phi_begin_rad);
        hi = std::min(hi, b.empty ? -core::unbounded : b.phi_end_rad);
      }
      if (!(hi > lo)) {
        res_.problems.push_back(problem("tool.radius_mm", R_,
                                        "radial passes: no angle of flank " + std::to_string(k) +
                                            " is reachable across the whole radial band; use helix passes or a smaller ball"));
        continue;
      }
      const double dphi = radial_step_rad(part_.flanks[k].surface, s_, r1_);
      const double passes = std::ceil((hi - lo) / dphi) + 1.0;
      if (2.0 * passes > budget_ - static_cast<double>(poses_)) {
        return over_budget(num(passes) + " radial passes on flank " + std::to_string(k));
      }
      int built = 0;
      for (const double phi : even_steps(lo, hi, dphi)) {
        const bool out = !zigzag_ || built % 2 == 0;
        chains.push_back(radial_pass(part_, k, phi, out ? r0_ : r1_, out ? r1_ : r0_, R_, tol_));
        ++built;
        if (beyond_budget(chains.back())) return over_budget("more than the limit after " + std::to_string(chains.size()) + " passes");
      }
    }
    return true;
  }

  /// Pencil passes along the roots beside a selected flank.
  bool pencil(const std::vector<int>& flanks) {
    for (const EdgeFlanks& e : flank_edges(part_)) {
      if (e.convex) continue;
      const bool want = std::find(flanks.begin(), flanks.end(), e.left) != flanks.end() ||
                        std::find(flanks.begin(), flanks.end(), e.right) != flanks.end();
      if (!want) continue;
      PassChain c = pencil_pass(part_, e, r0_, r1_, R_, tol_);
      if (beyond_budget(c)) return over_budget("more than the limit with the pencil passes");
      if (!c.poses.empty()) chains.push_back(std::move(c));
    }
    return true;
  }

  /// The tool axes of every pass: the policy, smoothing, and the axis steps bounded; the findings reported.
  bool tool_axes() {
    int missed = 0;
    int over = 0;
    std::size_t bounded = 0;  // poses of the chains done so far, with their axis steps bounded
    for (PassChain& c : chains) {
      execution_.check_stop();
      missed += assign_axes(part_, c.poses, c.moves, o_.axis);
      smooth_axes(c.poses, c.moves, o_.smoothing);
      const int still = bound_axis_steps(c, o_.smoothing.max_step_rad, R_, o_.max_poses - bounded);
      if (still < 0) return over_budget("with the tool-axis steps bounded by " + num(o_.smoothing.max_step_rad) + " rad");
      over += still;
      bounded += c.poses.size();
    }
    if (missed > 0) {
      res_.problems.push_back(problem("axis", missed,
                                      std::to_string(missed) + " poses where the tool-axis policy could not reach the "
                                                               "required clearance (flagged kFlagAxisLimited)"));
    }
    if (over > 0) {
      res_.problems.push_back(problem("smoothing.max_step_rad", o_.smoothing.max_step_rad,
                                      std::to_string(over) + " linear moves turn the tool axis by more than the bound"));
    }
    return true;
  }

  /// Adds the problem of a path beyond max_poses; false, for the caller to return.
  bool over_budget(const std::string& why) {
    res_.problems.push_back(too_many_poses(o_.max_poses, why));
    return false;
  }

 private:
  /// Radii at which a flank's angular band is sampled for the band reachable at every radius.
  static constexpr int kBandSamples = 64;

  bool beyond_budget(const PassChain& c) {
    execution_.check_stop();  // once per pass built
    poses_ += c.poses.size();
    return poses_ > o_.max_poses;
  }

  const PartFaces& part_;
  const PlanOptions& o_;
  double R_;
  double tol_;
  double s_;
  PlanResult& res_;
  const core::Execution& execution_;
  double r0_;
  double r1_;
  bool zigzag_;
  double budget_;
  std::size_t poses_ = 0;
};

}  // namespace

std::vector<core::Diagnostic> validate(const PlanOptions& o, const Tool& tool, const PartFaces& part) {
  std::vector<core::Diagnostic> out;
  const double R = tool.radius_mm;
  const std::string least = num(kMinTolerance_mm);
  if (!std::isfinite(o.scallop_mm) || o.scallop_mm < kMinTolerance_mm || (R > 0.0 && o.scallop_mm >= R)) {
    out.push_back(problem("scallop_mm", o.scallop_mm,
                          "the scallop height must be >= " + least + " mm and below the ball radius " + num(R)));
  }
  if (!std::isfinite(o.gouge_tolerance_mm) || o.gouge_tolerance_mm < kMinTolerance_mm) {
    out.push_back(problem("gouge_tolerance_mm", o.gouge_tolerance_mm, "must be a length >= " + least + " mm"));
  }
  if (!std::isfinite(o.chord_tolerance_mm) || o.chord_tolerance_mm < kMinTolerance_mm ||
      (R > 0.0 && o.chord_tolerance_mm >= R)) {
    out.push_back(problem("chord_tolerance_mm", o.chord_tolerance_mm,
                          "the chord tolerance must be >= " + least + " mm and below the ball radius " + num(R)));
  }
  if (o.max_poses < 1) out.push_back(problem("max_poses", 0.0, "must be >= 1"));
  const double r0 = o.r_min_mm.value_or(part.r_inner_mm);
  const double r1 = o.r_max_mm.value_or(part.r_outer_mm);
  if (!(r0 >= part.r_inner_mm - 1e-12) || !(r0 < part.r_outer_mm)) {
    out.push_back(problem("r_min_mm", r0, "must be in [" + num(part.r_inner_mm) + ", " + num(part.r_outer_mm) + ")"));
  }
  if (!(r1 <= part.r_outer_mm + 1e-12) || !(r1 > r0)) {
    out.push_back(problem("r_max_mm", r1, "must be in (r_min_mm, " + num(part.r_outer_mm) + "]"));
  }
  if (!(o.smoothing.max_step_rad >= kMinAxisStep_rad)) {
    out.push_back(problem("smoothing.max_step_rad", o.smoothing.max_step_rad, "must be >= " + num(kMinAxisStep_rad) + " rad"));
  }
  if (!(o.smoothing.weight > 0.0 && o.smoothing.weight <= 1.0)) {
    out.push_back(problem("smoothing.weight", o.smoothing.weight, "must be in (0, 1]"));
  }
  if (o.smoothing.iterations < 0) {
    out.push_back(problem("smoothing.iterations", o.smoothing.iterations, "must be >= 0"));
  }
  if (const auto* lt = std::get_if<LeadTilt>(&o.axis)) {
    if (!(std::abs(lt->lead_rad) < 1.5707963267948966)) out.push_back(problem("axis.lead_rad", lt->lead_rad, "must be in (-pi/2, pi/2)"));
    if (!(std::abs(lt->tilt_rad) < 1.5707963267948966)) out.push_back(problem("axis.tilt_rad", lt->tilt_rad, "must be in (-pi/2, pi/2)"));
  }
  if (const auto* cs = std::get_if<ClearanceSearch>(&o.axis)) {
    if (!cs->clearance) {
      core::Diagnostic d;
      d.key = "axis.clearance";
      d.message = "the clearance-search policy needs a clearance callback (from the collision module)";
      out.push_back(d);
    }
    if (!(cs->max_tilt_rad > 0.0)) out.push_back(problem("axis.max_tilt_rad", cs->max_tilt_rad, "must be > 0 rad"));
  }
  const LinkOptions& l = o.linking;
  if (!(l.clearance_mm > 0.0)) out.push_back(problem("linking.clearance_mm", l.clearance_mm, "must be > 0 mm"));
  if (!(l.retract_mm > 0.0)) out.push_back(problem("linking.retract_mm", l.retract_mm, "must be > 0 mm"));
  if (!(l.direct_link_max_mm >= 0.0)) out.push_back(problem("linking.direct_link_max_mm", l.direct_link_max_mm, "must be >= 0 mm"));
  if (!(l.lead_radius_mm >= 0.0)) out.push_back(problem("linking.lead_radius_mm", l.lead_radius_mm, "must be >= 0 mm"));
  if (!(l.link_gouge_tolerance_mm >= 0.0)) {
    out.push_back(problem("linking.link_gouge_tolerance_mm", l.link_gouge_tolerance_mm, "must be >= 0 mm"));
  }
  if (l.clearance_kind == ClearanceKind::Cylinder && l.cylinder_radius_mm != 0.0 &&
      !(l.cylinder_radius_mm > part.r_outer_mm + R)) {
    out.push_back(problem("linking.cylinder_radius_mm", l.cylinder_radius_mm,
                          "must be 0 (automatic) or > r_outer + R = " + num(part.r_outer_mm + R)));
  }
  return out;
}

bool selected(const PartFaces& part, int k, FlankSelection s) {
  const drive::FlankKind kind = part.flanks[static_cast<std::size_t>(k)].kind;
  switch (s) {
    case FlankSelection::All: return true;
    case FlankSelection::Working: return kind == drive::FlankKind::Working;
    case FlankSelection::Return: return kind == drive::FlankKind::Return;
  }
  return false;
}

std::vector<int> selected_flanks(const PartFaces& part, FlankSelection selection) {
  std::vector<int> out;
  for (int k = 0; k < static_cast<int>(part.flanks.size()); ++k) {
    if (selected(part, k, selection)) out.push_back(k);
  }
  return out;
}

PlanResult plan_finishing(const PartFaces& part, const Tool& tool, const PlanOptions& o, const core::Execution& execution) {
  PlanResult res;
  for (core::Diagnostic d : validate(tool)) {
    d.key = "tool." + d.key;
    res.problems.push_back(std::move(d));
  }
  if (res.problems.empty() && tool.shape != ToolShape::Ball) {  // the strategies place ball contacts
    res.problems.push_back({"", "tool.shape", 0, 0, shape_name(tool.shape),
                            "the finishing strategies plan ball contacts: allowed: a ball end mill (shape = \"ball\")"});
  }
  if (!res.problems.empty()) return res;
  res.problems = validate(o, tool, part);
  if (!res.problems.empty()) return res;

  const double R = tool.radius_mm;
  const double tol = std::min(o.chord_tolerance_mm, 0.8 * o.gouge_tolerance_mm);
  res.reach = reachability(part, R);
  const int n = static_cast<int>(part.flanks.size());
  std::vector<int> flanks;
  for (int k = 0; k < n; ++k) {
    if (!selected(part, k, o.flanks)) continue;
    if (!res.reach.flanks[k].reachable_anywhere) {
      for (const core::Diagnostic& d : res.reach.problems) {
        if (d.flank == k) {
          core::Diagnostic e = d;
          e.key = "tool." + d.key;
          res.problems.push_back(e);
        }
      }
      continue;
    }
    flanks.push_back(k);
  }
  if (!res.problems.empty()) return res;
  if (flanks.empty()) {
    core::Diagnostic d;
    d.key = "flanks";
    d.message = "the selection holds no flank of this part";
    res.problems.push_back(d);
    return res;
  }

  const double s = scallop_stepover_mm(R, o.scallop_mm);
  res.stats.stepover_mm = s;
  PassBuilder passes(part, o, R, tol, s, res, execution);
  const bool built = (o.strategy == Strategy::Helix ? passes.helix(flanks) : passes.radial(flanks)) &&
                     (!o.pencil_passes || passes.pencil(flanks)) && passes.tool_axes();
  if (!built) return res;
  std::vector<PassChain>& chains = passes.chains;

  LinkResult linked = link_passes(part, R, chains, o.linking);
  if (linked.path.poses.size() > o.max_poses) {
    passes.over_budget(std::to_string(linked.path.poses.size()) + " poses with the links");
    return res;
  }
  res.path = std::move(linked.path);
  for (core::Diagnostic& d : linked.problems) {
    d.key = "linking." + d.key;
    res.problems.push_back(std::move(d));
  }
  PlanStats& st = res.stats;
  st.passes = static_cast<int>(res.path.passes.size());
  st.poses = static_cast<int>(res.path.poses.size());
  for (std::size_t i = 0; i < res.path.moves.size(); ++i) {
    if (std::holds_alternative<ScrewMove>(res.path.moves[i])) {
      ++st.screw_moves;
    } else {
      ++st.linear_moves;
    }
  }
  for (const PassInfo& p : res.path.passes) {
    for (std::size_t i = p.first_pose; i < p.last_pose; ++i) st.pass_length_mm += move_length_mm(res.path, i);
  }
  st.max_axis_step_rad = max_axis_step_rad(res.path.poses, res.path.moves);
  res.ok = true;
  return res;
}

}  // namespace helicam::toolpath
