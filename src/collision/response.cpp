#include "helicam/collision/response.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "evaluator.hpp"

namespace helicam::collision {

namespace {

using core::problem;

using toolpath::Pose;
using toolpath::Toolpath;
using Vec = Eigen::Vector3d;

/// Distance along the axis that brings the ball centre to height z (at least 0); nearly horizontal axes
/// are treated as if they leaned 0.1 upward, so the lift stays finite.
double lift_to(const Pose& p, double z) { return std::max(0.0, (z - p.center_mm.z()) / std::max(p.axis.z(), 0.1)); }

Pose lifted(const Pose& p, double t, toolpath::FeedKind feed) {
  Pose q = p;
  q.center_mm += t * p.axis;
  q.feed = feed;
  q.flags |= toolpath::kFlagNoContact;
  q.pass = -1;
  return q;
}

struct Offending {
  std::set<std::size_t> poses;
  std::set<std::size_t> moves;
};

Offending offending(const GougeReport& r) {
  Offending o;
  for (const GougeEvent& e : r.events) (e.on_move ? o.moves : o.poses).insert(e.pose);
  return o;
}

Toolpath trim(const Toolpath& in, const Offending& bad, double safe_z, std::size_t& links) {
  Toolpath out;
  out.ball_radius_mm = in.ball_radius_mm;
  const std::size_t n = in.poses.size();
  std::vector<int> new_index(n, -1);
  std::vector<int> pass_of(n, -1);
  for (std::size_t k = 0; k < in.passes.size(); ++k) {
    for (std::size_t i = in.passes[k].first_pose; i <= in.passes[k].last_pose && i < n; ++i) pass_of[i] = static_cast<int>(k);
  }
  std::optional<std::size_t> prev;  // last kept input pose
  int open_pass = -1;               // index in out.passes of the pass being extended
  int open_source = -1;             // its source pass
  for (std::size_t i = 0; i < n; ++i) {
    if (bad.poses.count(i)) continue;
    Pose p = in.poses[i];
    const bool joined = prev && *prev + 1 == i && !bad.moves.count(*prev);
    if (prev && !joined) {
      // Link: retract from the last kept pose, rapid above this one, approach along its axis.
      const Pose& last = out.poses.back();
      out.poses.push_back(lifted(last, lift_to(last, safe_z), toolpath::FeedKind::Retract));
      out.moves.emplace_back(toolpath::LinearMove{});
      out.poses.push_back(lifted(p, lift_to(p, safe_z), toolpath::FeedKind::Rapid));
      out.moves.emplace_back(toolpath::LinearMove{});
      p.feed = toolpath::FeedKind::Plunge;
      ++links;
      open_pass = -1;
    }
    if (!out.poses.empty()) out.moves.push_back(joined ? in.moves[*prev] : toolpath::Move{toolpath::LinearMove{}});
    new_index[i] = static_cast<int>(out.poses.size());
    if (pass_of[i] >= 0) {
      if (open_pass < 0 || open_source != pass_of[i]) {
        toolpath::PassInfo info = in.passes[static_cast<std::size_t>(pass_of[i])];
        info.first_pose = out.poses.size();
        out.passes.push_back(info);
        open_pass = static_cast<int>(out.passes.size()) - 1;
        open_source = pass_of[i];
      }
      out.passes[static_cast<std::size_t>(open_pass)].last_pose = out.poses.size();
      p.pass = open_pass;
    } else {
      p.pass = -1;
      open_pass = -1;
    }
    out.poses.push_back(p);
    prev = i;
  }
  return out;
}

}  // namespace

std::vector<core::Diagnostic> validate(const ResponseOptions& o) {
  std::vector<core::Diagnostic> out;
  if (!(o.safe_margin_mm > 0.0) || !std::isfinite(o.safe_margin_mm)) {
    out.push_back(problem("safe_margin_mm", o.safe_margin_mm, "must be a finite length > 0 [mm]"));
  }
  if (!(o.lift_resolution_mm > 0.0) || !std::isfinite(o.lift_resolution_mm)) {
    out.push_back(problem("lift_resolution_mm", o.lift_resolution_mm, "must be a finite length > 0 [mm]"));
  }
  if (o.safe_z_mm && !std::isfinite(*o.safe_z_mm)) out.push_back(problem("safe_z_mm", *o.safe_z_mm, "must be finite [mm]"));
  return out;
}

ResponseResult respond(const GougeChecker& checker, const Toolpath& path, const toolpath::Tool& tool,
                       const CheckOptions& check, const ResponseOptions& options) {
  if (auto problems = validate(options); !problems.empty()) throw core::InvalidInput(problems);
  ResponseResult out;
  out.report = check_toolpath(checker, path, tool, check);
  if (out.report.clean() || options.kind == ResponseKind::Fail) {
    out.ok = out.report.clean();
    if (!out.ok) out.error = describe(*out.report.worst());
    out.path = path;
    out.after = out.report;
    return out;
  }
  const double safe_z = options.safe_z_mm.value_or(checker.top_z_mm() + tool.radius_mm + options.safe_margin_mm);
  if (options.kind == ResponseKind::Trim) {
    const Offending bad = offending(out.report);
    out.path = trim(path, bad, safe_z, out.links_added);
    out.poses_dropped = bad.poses.size();
  } else {
    // Retract: lift each offending pose (and both ends of an offending move) by the least clearing height.
    const detail::Evaluator ev(checker, tool, check);
    out.path = path;
    std::vector<double> lift(path.poses.size(), 0.0);
    Offending bad = offending(out.report);
    for (int round = 0; round < 4 && (!bad.poses.empty() || !bad.moves.empty()); ++round) {
      std::set<std::size_t> targets = bad.poses;
      for (const std::size_t m : bad.moves) {
        targets.insert(m);
        targets.insert(m + 1);
      }
      for (const std::size_t i : targets) {
        const Pose& base = path.poses[i];
        const double top = lift_to(base, safe_z);
        double lo = lift[i];
        double hi = std::max(lo, options.lift_resolution_mm);
        const auto clears = [&](double t) { return ev.clear(lifted(base, t, base.feed)); };
        if (round > 0 && lo > 0.0) hi = 2.0 * lo;  // a move still gouges: lift its ends further
        while (hi < top && !clears(hi)) {
          lo = hi;
          hi *= 2.0;
        }
        hi = std::min(hi, std::max(top, lo));
        while (hi - lo > options.lift_resolution_mm && clears(hi)) {
          const double mid = 0.5 * (lo + hi);
          if (clears(mid)) hi = mid; else lo = mid;
        }
        lift[i] = hi;
        Pose q = lifted(base, hi, base.feed);
        q.pass = base.pass;
        out.path.poses[i] = q;
        if (i > 0) out.path.moves[i - 1] = toolpath::LinearMove{};  // no longer a screw between the poses
        if (i < out.path.moves.size()) out.path.moves[i] = toolpath::LinearMove{};
      }
      bad = offending(check_toolpath(checker, out.path, tool, check));
    }
    for (const double t : lift) out.poses_lifted += t > 0.0 ? 1 : 0;
  }
  out.after = check_toolpath(checker, out.path, tool, check);
  out.ok = out.after.clean();
  return out;
}

ToolClearance::ToolClearance(const GougeChecker& checker, const toolpath::Tool& tool, const CheckOptions& options)
    : eval_(std::make_shared<const detail::Evaluator>(checker, tool, options)) {}

double ToolClearance::operator()(const Pose& pose) const { return eval_->body_clearance(pose); }

}  // namespace helicam::collision
