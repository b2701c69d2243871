#include "helicam/toolpath/rough.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "helicam/core/parallel.hpp"
#include "helicam/core/units.hpp"
#include "helicam/toolpath/drop_cutter.hpp"

namespace helicam::toolpath {

namespace {

using core::problem;

/// Consecutive screw pieces whose pitches agree to this are one move [mm/rad].
constexpr double kSamePitch = 1e-9;
/// Halvings of a piece before it is accepted whatever its error (2 pi / 2^30 rad: far below any tolerance).
constexpr int kMaxHalvings = 30;

/// C(theta) of one sweep (file comment of the header): the CL point at radius rho from theta0 over the signed angle
/// `span` (2 pi: a ring; a wedge's arcs run either way), its floor putting the tip at f0 at theta0 and descending
/// linearly to f1 at theta0 + span (f0 = f1 but on a ramp).
struct Sweep {
  const surface::PartFaces* part = nullptr;
  const Tool* grown = nullptr;
  double rho = 0.0;
  double corner = 0.0;  ///< the real tool's corner radius: the CL point's height above the tip [mm]
  double theta0 = 0.0;
  double span = core::two_pi;
  double f0 = 0.0, f1 = 0.0;

  struct Sample {
    double theta = 0.0;
    double z = 0.0;                       ///< C(theta) [mm]
    std::optional<DropContact> contact;   ///< where the target decides: the grown tool's contact on the design
  };

  Sample at(double theta) const {
    Sample s;
    s.theta = theta;
    const double floor_cl = f0 + (f1 - f0) * (theta - theta0) / span + corner;
    s.z = floor_cl;
    if (std::optional<DropContact> c = drop_cutter(*part, rho * std::cos(theta), rho * std::sin(theta), *grown);
        c && c->center_mm.z() > floor_cl) {
      s.z = c->center_mm.z();
      s.contact = c;
    }
    return s;
  }
};

/// Height of the screw from a to b at theta (linear in theta at constant radius).
double on_chord(const Sweep::Sample& a, const Sweep::Sample& b, double theta) {
  return a.z + (b.z - a.z) * (theta - a.theta) / (b.theta - a.theta);
}

/// Appends the samples after `a` up to and including `b` that make every piece within tol of C at its mid and
/// quarter points (the caller passes half its chord tolerance: C's pieces are lines or concave, their chords'
/// largest error lies between those points).
void refine(const Sweep& sweep, const Sweep::Sample& a, const Sweep::Sample& b, double tol, int depth,
            std::vector<Sweep::Sample>& out) {
  const double h = b.theta - a.theta;
  const Sweep::Sample m = sweep.at(a.theta + 0.5 * h);
  bool fine = depth >= kMaxHalvings || std::abs(m.z - on_chord(a, b, m.theta)) <= tol;
  if (fine && depth < kMaxHalvings) {
    for (const double q : {0.25, 0.75}) {
      const Sweep::Sample s = sweep.at(a.theta + q * h);
      if (std::abs(s.z - on_chord(a, b, s.theta)) > tol) {
        fine = false;
        break;
      }
    }
  }
  if (fine) {
    out.push_back(b);
    return;
  }
  refine(sweep, a, m, tol, depth + 1, out);
  refine(sweep, m, b, tol, depth + 1, out);
}

/// The poses and screw moves of one sweep, the first pose included.
struct SweepPath {
  std::vector<Pose> poses;
  std::vector<Move> moves;
};

SweepPath plan_sweep(const Sweep& sweep, double tol) {
  // Every feature of C is at least the grown tool's footprint wide (it is a maximum over that footprint), so
  // samples half a footprint radius apart see them all; refine() then resolves them.
  const double reach = std::min(0.5 * sweep.grown->radius_mm / sweep.rho, 0.1);
  const int n0 = std::max(16, static_cast<int>(std::ceil(std::abs(sweep.span) / reach)));
  std::vector<Sweep::Sample> samples{sweep.at(sweep.theta0)};
  for (int k = 1; k <= n0; ++k) {
    const Sweep::Sample b = sweep.at(sweep.theta0 + sweep.span * k / n0);
    const Sweep::Sample a = samples.back();
    refine(sweep, a, b, 0.5 * tol, 0, samples);
  }
  // Merge pieces of one pitch.
  std::vector<Sweep::Sample> kept{samples.front()};
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (kept.size() >= 2) {
      const Sweep::Sample& p = kept[kept.size() - 2];
      const Sweep::Sample& q = kept.back();
      const double pitch_pq = (q.z - p.z) / (q.theta - p.theta);
      const double pitch_qs = (samples[i].z - q.z) / (samples[i].theta - q.theta);
      if (std::abs(pitch_pq - pitch_qs) <= kSamePitch) kept.pop_back();
    }
    kept.push_back(samples[i]);
  }
  SweepPath out;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Sweep::Sample& s = kept[i];
    Pose p;
    p.center_mm = {sweep.rho * std::cos(s.theta), sweep.rho * std::sin(s.theta), s.z};
    p.axis = Eigen::Vector3d::UnitZ();
    if (s.contact) {
      p.contact_mm = s.contact->contact_mm;
      p.flank = s.contact->flank;
      p.r_mm = s.contact->r_mm;
      p.phi_rad = s.contact->phi_rad;
    } else {
      p.contact_mm = p.center_mm - sweep.corner * p.axis;
      p.flags |= kFlagNoContact;
    }
    out.poses.push_back(p);
    if (i > 0) {
      const double du = s.theta - kept[i - 1].theta;
      out.moves.push_back(ScrewMove{du, (s.z - kept[i - 1].z) / du});
    }
  }
  return out;
}

/// The design's lowest point [mm]: the least end height of its upward flanks.
double design_low_mm(const surface::PartFaces& part) {
  double low = core::unbounded;
  for (const surface::Flank& f : part.flanks) {
    if (f.surface.outward != 1) continue;
    low = std::min({low, f.surface.z_at(f.surface.domain.phi_min_rad), f.surface.z_at(f.surface.domain.phi_max_rad)});
  }
  return low;
}

}  // namespace

std::vector<core::Diagnostic> validate(const RoughOptions& o) {
  std::vector<core::Diagnostic> out;
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(o.stepdown_mm) || !(o.stepdown_mm > 0.0)) out.push_back(problem("stepdown_mm", o.stepdown_mm, "must be > 0 mm"));
  if (!finite(o.stepover_mm) || !(o.stepover_mm >= 0.0)) {
    out.push_back(problem("stepover_mm", o.stepover_mm, "must be >= 0 mm (0: stepover_fraction of the tool diameter)"));
  }
  if (!finite(o.stepover_fraction) || !(o.stepover_fraction > 0.0 && o.stepover_fraction <= 1.0)) {
    out.push_back(problem("stepover_fraction", o.stepover_fraction, "must be in (0, 1] (of the tool diameter)"));
  }
  if (!finite(o.stock_to_leave_mm) || !(o.stock_to_leave_mm >= 0.0)) {
    out.push_back(problem("stock_to_leave_mm", o.stock_to_leave_mm, "must be >= 0 mm"));
  }
  if (!finite(o.chord_tolerance_mm) || !(o.chord_tolerance_mm > 0.0)) {
    out.push_back(problem("chord_tolerance_mm", o.chord_tolerance_mm, "must be > 0 mm"));
  }
  if (!finite(o.entry_clearance_mm) || !(o.entry_clearance_mm > 0.0)) {
    out.push_back(problem("entry_clearance_mm", o.entry_clearance_mm, "must be > 0 mm"));
  }
  if (!finite(o.ramp_angle_rad) || !(o.ramp_angle_rad > 0.0 && o.ramp_angle_rad < 0.5 * core::pi)) {
    out.push_back(problem("ramp_angle_rad", o.ramp_angle_rad, "must be in (0, pi/2) rad"));
  }
  if (!finite(o.side_clearance_mm) || !(o.side_clearance_mm > 0.0)) {
    out.push_back(problem("side_clearance_mm", o.side_clearance_mm, "must be > 0 mm"));
  }
  return out;
}

RoughPlan plan_rough(const surface::PartFaces& part, const surface::Stock& stock, const Tool& tool,
                     const RoughOptions& o, const core::Execution& execution) {
  std::vector<core::Diagnostic> problems;
  for (core::Diagnostic d : validate(o)) {
    d.key = "rough." + d.key;
    problems.push_back(std::move(d));
  }
  for (core::Diagnostic d : validate(tool)) {
    d.key = "tool." + d.key;
    problems.push_back(std::move(d));
  }
  if (!problems.empty()) throw core::InvalidInput(std::move(problems));

  const double s = o.stock_to_leave_mm;
  const Tool grown = grown_tool(tool, s);
  const double corner = corner_radius_of(tool);
  const double top = surface::bounding_annulus(stock, part).z_max_mm;
  const double low = design_low_mm(part) + s;  // no tip touching the target is lower
  if (!(top > low)) {
    throw core::InvalidInput({problem("stock", top,
                                      "the blank's top must be above the lowest point of the target (the design's "
                                      "lowest point + stock to leave = " + core::format_number(low) + " mm)")});
  }

  RoughPlan plan;
  plan.stepover_mm = o.stepover_mm > 0.0 ? o.stepover_mm : o.stepover_fraction * 2.0 * tool.radius_mm;
  const double band = part.r_outer_mm - part.r_inner_mm;
  const int gaps = std::max(1, static_cast<int>(std::ceil(band / plan.stepover_mm - 1e-9)));
  for (int j = 0; j <= gaps; ++j) plan.ring_radii_mm.push_back(part.r_outer_mm - band * j / gaps);
  const int layers = std::max(1, static_cast<int>(std::ceil((top - low) / o.stepdown_mm - 1e-9)));
  for (int k = 1; k <= layers; ++k) plan.layer_tip_z_mm.push_back(top - (top - low) * k / layers);

  // A wedge's arcs run on until the tool stands side_clearance_mm beyond its angular sides, where the blank ends:
  // the CL point at radius rho and angle phi_end + m is rho sin m >= R + c from the side's radial line.
  if (!part.full_turn) {
    const double clear = tool.radius_mm + o.side_clearance_mm;
    const double margin = clear < part.r_inner_mm ? std::asin(clear / part.r_inner_mm) : core::unbounded;
    if (!(part.phi_end_rad - part.phi_begin_rad + 2.0 * margin < core::two_pi)) {
      throw core::InvalidInput({problem(
          "tool.radius_mm", tool.radius_mm,
          "with side_clearance_mm the tool cannot pass beside the wedge's sides: allowed: the tool radius + "
          "side_clearance_mm (" + core::format_number(clear) + " mm) less than the wedge's inner radius " +
              core::format_number(part.r_inner_mm) + " mm, and the wedge's extent widened by asin((radius + "
              "side_clearance_mm) / inner radius) either side less than a full turn")});
    }
    plan.arc_begin_rad = part.phi_begin_rad - margin;
    plan.arc_end_rad = part.phi_end_rad + margin;
  }

  // Every sweep in cutting order: per layer a ramp on its first ring, then each ring; rings alternate outward-in and
  // inward-out from layer to layer. A full turn's sweeps are revolutions from theta = 0; a wedge's are its arcs, each
  // from the side the previous one ended on (a zigzag). A ramp takes as many sweeps as keep its descent at most
  // ramp_angle_rad steep along the CL path (at least one), back and forth along a wedge's first arc.
  std::vector<Sweep> sweeps;
  const int rings = static_cast<int>(plan.ring_radii_mm.size());
  const double arc = plan.arc_end_rad - plan.arc_begin_rad;
  const double ramp_slope = std::tan(o.ramp_angle_rad);
  bool at_end = false;  // a wedge's next arc starts at arc_end_rad (else at arc_begin_rad)
  const auto next_sweep = [&](double rho, double f0, double f1) {
    Sweep sweep{&part, &grown, rho, corner, 0.0, core::two_pi, f0, f1};
    if (!part.full_turn) {
      sweep.theta0 = at_end ? plan.arc_end_rad : plan.arc_begin_rad;
      sweep.span = at_end ? -arc : arc;
      at_end = !at_end;
    }
    return sweep;
  };
  double previous = top + o.entry_clearance_mm;
  for (int k = 0; k < layers; ++k) {
    const double f = plan.layer_tip_z_mm[static_cast<std::size_t>(k)];
    for (int i = 0; i < rings; ++i) {
      const int j = k % 2 == 0 ? i : rings - 1 - i;
      const double rho = plan.ring_radii_mm[static_cast<std::size_t>(j)];
      if (i == 0) {
        const int n = std::max(1, static_cast<int>(std::ceil((previous - f) / (rho * arc * ramp_slope) - 1e-9)));
        plan.ramp_passes.push_back(n);
        for (int q = 0; q < n; ++q) {
          const double f0 = q == 0 ? previous : previous + (f - previous) * q / n;
          const double f1 = q + 1 == n ? f : previous + (f - previous) * (q + 1) / n;
          sweeps.push_back(next_sweep(rho, f0, f1));
        }
      }
      sweeps.push_back(next_sweep(rho, f, f));
    }
    previous = f;
  }
  std::vector<SweepPath> paths(sweeps.size());
  execution.add_total(sweeps.size());
  core::parallel_for(sweeps.size(), execution, [&](std::size_t i) {
    paths[i] = plan_sweep(sweeps[i], o.chord_tolerance_mm);
    execution.add_done(1);
  }, 1);

  Toolpath& path = plan.path;
  path.ball_radius_mm = tool.radius_mm;
  path.shape = tool.shape;
  path.corner_radius_mm = tool.shape == ToolShape::Bull ? tool.corner_radius_mm : 0.0;
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    SweepPath& r = paths[i];
    // The first sweep starts in the air above the blank (reached at rapid traverse). A sweep that starts where the
    // previous one ended (a ring after its ramp, a ramp on the ring the previous layer ended on, a wedge's arc after
    // the previous pass of its ramp) goes on from there; any other is reached by a straight step from the previous
    // ring at the same angle (on a wedge beyond its side).
    std::size_t first = 0;
    if (i == 0) {
      r.poses.front().feed = FeedKind::Rapid;
    } else if ((r.poses.front().center_mm - path.poses.back().center_mm).norm() < 1e-9) {
      first = 1;
    } else {
      path.moves.push_back(LinearMove{});
    }
    PassInfo pass;
    pass.kind = PassKind::Ring;
    pass.first_pose = first == 1 ? path.poses.size() - 1 : path.poses.size();
    pass.r_mm = sweeps[i].rho;
    const int pass_index = static_cast<int>(path.passes.size());
    for (std::size_t q = first; q < r.poses.size(); ++q) {
      Pose p = r.poses[q];
      p.pass = pass_index;
      path.poses.push_back(p);
      if (q > 0) path.moves.push_back(r.moves[q - 1]);
    }
    pass.last_pose = path.poses.size() - 1;
    path.passes.push_back(pass);
  }
  const double retract_z = top + o.entry_clearance_mm + corner;
  Pose end = path.poses.back();
  end.center_mm.z() = retract_z;
  end.contact_mm = end.center_mm - corner * end.axis;
  end.flags = kFlagNoContact;
  end.flank = -1;
  end.pass = -1;
  end.feed = FeedKind::Retract;
  path.poses.push_back(end);
  path.moves.push_back(LinearMove{});
  return plan;
}

}  // namespace helicam::toolpath
