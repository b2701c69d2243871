#include "helicam/toolpath/plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "support.hpp"

namespace helicam::toolpath {
namespace {

bool has_key(const std::vector<core::Diagnostic>& v, const std::string& key) {
  return std::any_of(v.begin(), v.end(), [&](const core::Diagnostic& d) { return d.key == key; });
}

/// Checks the exactness invariants of every cutting pose and returns the smallest exact clearance.
void check_poses(const surface::PartFaces& part, const PlanResult& res, double R, int dense_every) {
  int checked = 0;
  for (std::size_t i = 0; i < res.path.poses.size(); ++i) {
    const Pose& p = res.path.poses[i];
    if (p.flags & kFlagNoContact) continue;
    ASSERT_GE(p.flank, 0);
    const surface::HelicoidFlank& f = part.flanks[p.flank].surface;
    // At distance R from the exact contact point.
    ASSERT_NEAR((p.center_mm - p.contact_mm).norm(), R, 1e-9) << i;
    if (!(p.flags & kFlagCrestPivot)) {
      // Along the exact normal of the contact's (r, phi).
      ASSERT_LT((p.contact_mm - f.point(p.r_mm, p.phi_rad)).norm(), 1e-9) << i;
      ASSERT_LT((p.center_mm - (p.contact_mm + R * f.normal(p.r_mm, p.phi_rad))).norm(), 1e-9) << i;
    }
    // No closer than R - 0.5 um to the exact part.
    ASSERT_GE(test::exact_distance(part, p.center_mm), R - 0.5e-3) << i;
    if (++checked % dense_every == 0) {
      ASSERT_GE(test::sampled_distance(part, p.center_mm, 1.5 * R, R / 40.0), R - 0.5e-3) << i;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(Plan, HelixPosesAreExactAndGougeFree) {
  for (const auto& d : {helicam::test::d1(), helicam::test::d2()}) {
    for (const auto& [part, R] : {std::pair{test::cam(d), 3.0}, std::pair{test::gear(d), 0.5}}) {
      PlanOptions o;
      o.r_min_mm = 30.0;
      o.r_max_mm = 31.0;
      const PlanResult res = plan_finishing(part, test::ball(R), o);
      ASSERT_TRUE(res.ok);
      check_poses(part, res, R, 7);
      // Screws sampled at 1 um: every sample is exact too.
      const Toolpath s = sampled(res.path, 0.001);
      for (std::size_t i = 0; i < s.poses.size(); i += 13) {
        const Pose& p = s.poses[i];
        if (p.flags & (kFlagNoContact | kFlagCrestPivot)) continue;
        ASSERT_GE(test::exact_distance(part, p.center_mm), R - 0.5e-3);
      }
    }
  }
}

TEST(Plan, RadialAndPartialSelectionsAreGougeFree) {
  const auto d = helicam::test::d2();
  const auto part = test::gear(d);
  for (const FlankSelection sel : {FlankSelection::Working, FlankSelection::Return}) {
    PlanOptions o;
    o.flanks = sel;
    o.strategy = Strategy::Radial;
    o.r_min_mm = 40.0;
    o.r_max_mm = 41.0;
    const PlanResult res = plan_finishing(part, test::ball(0.5), o);
    ASSERT_TRUE(res.ok);
    check_poses(part, res, 0.5, 50);
  }
  PlanOptions o;
  o.flanks = FlankSelection::Working;
  o.r_min_mm = 44.0;
  const PlanResult res = plan_finishing(part, test::ball(0.5), o);
  ASSERT_TRUE(res.ok);
  check_poses(part, res, 0.5, 11);
}

/// Remaining material height above surface point P along its normal n, left by balls centred on the
/// given CL curve c(t), t in [a, b] (densely sampled, then refined): the exact scallop.
template <class Curve>
double uncut_height(const Eigen::Vector3d& P, const Eigen::Vector3d& n, const Curve& c, double a, double b, double R) {
  const auto entry = [&](double t) {
    const Eigen::Vector3d dd = P - c(t);
    const double bn = dd.dot(n);
    const double disc = bn * bn - (dd.squaredNorm() - R * R);
    return disc < 0.0 ? 1e300 : -bn - std::sqrt(disc);
  };
  const int N = 4000;
  int best = 0;
  double bv = 1e300;
  for (int i = 0; i <= N; ++i) {
    const double v = entry(a + (b - a) * i / N);
    if (v < bv) {
      bv = v;
      best = i;
    }
  }
  double lo = a + (b - a) * std::max(0, best - 1) / N;
  double hi = a + (b - a) * std::min(N, best + 1) / N;
  for (int it = 0; it < 100; ++it) {
    const double m1 = lo + (hi - lo) / 3;
    const double m2 = hi - (hi - lo) / 3;
    (entry(m1) < entry(m2) ? hi : lo) = entry(m1) < entry(m2) ? m2 : m1;
  }
  return std::max(0.0, std::min(bv, entry(0.5 * (lo + hi))));
}

TEST(Plan, ExactScallopBetweenNeighbouringPassesIsWithinTarget) {
  const double target = 0.002;
  for (const auto& d : {helicam::test::d1(), helicam::test::d2()}) {
    for (const auto& [part, R] : {std::pair{test::cam(d), 3.0}, std::pair{test::gear(d), 0.5}}) {
      // Helix passes: two neighbouring pass radii from the plan.
      PlanOptions o;
      o.r_min_mm = 37.0;
      o.r_max_mm = 37.0 + 3.0 * scallop_stepover_mm(R, target);
      o.pencil_passes = false;
      const PlanResult res = plan_finishing(part, test::ball(R), o);
      ASSERT_TRUE(res.ok);
      ASSERT_GE(res.path.passes.size(), 2u);
      const double r1 = res.path.passes[0].r_mm;
      const double r2 = res.path.passes[1].r_mm;
      const surface::HelicoidFlank& f = part.flanks[0].surface;
      const double phi0 = 0.5 * (f.domain.phi_min_rad + f.domain.phi_max_rad);
      double worst = 0.0;
      for (int i = 1; i < 20; ++i) {
        const double r = r1 + (r2 - r1) * i / 20.0;
        const Eigen::Vector3d P = f.point(r, phi0);
        const Eigen::Vector3d n = f.normal(r, phi0);
        double h = 1e300;
        for (const double rp : {r1, r2}) {
          const auto c = [&](double phi) -> Eigen::Vector3d { return f.point(rp, phi) + R * f.normal(rp, phi); };
          h = std::min(h, uncut_height(P, n, c, phi0 - 2.0 * R / r, phi0 + 2.0 * R / r, R));
        }
        worst = std::max(worst, h);
      }
      EXPECT_LE(worst, target * (1.0 + 1e-6));
      EXPECT_GT(worst, 0.5 * target);  // the stepover is not wastefully small
      // Radial passes: two neighbouring phi from the plan, scallop at mid radius across the chords.
      PlanOptions ro;
      ro.strategy = Strategy::Radial;
      ro.flanks = FlankSelection::Working;
      ro.r_min_mm = 36.0;
      ro.r_max_mm = 38.0;
      ro.pencil_passes = false;
      const PlanResult rr = plan_finishing(part, test::ball(R), ro);
      ASSERT_TRUE(rr.ok);
      const std::size_t mid = rr.path.passes.size() / 2;
      const PassInfo& A = rr.path.passes[mid];
      const PassInfo& B = rr.path.passes[mid + 1];
      ASSERT_EQ(A.flank, B.flank);
      const surface::HelicoidFlank& g = part.flanks[A.flank].surface;
      // The swept volume of a pass is the union of balls along its chords.
      const auto chords = [&](const PassInfo& p) {
        return [&, p](double t) {
          const double span = static_cast<double>(p.last_pose - p.first_pose);
          const double u = std::clamp(t, 0.0, span);
          const std::size_t k = std::min(static_cast<std::size_t>(u), p.last_pose - p.first_pose - 1);
          const double w = u - static_cast<double>(k);
          const Eigen::Vector3d a = rr.path.poses[p.first_pose + k].center_mm;
          const Eigen::Vector3d b = rr.path.poses[p.first_pose + k + 1].center_mm;
          Eigen::Vector3d q = a + w * (b - a);
          return q;
        };
      };
      double rworst = 0.0;
      for (const double r : {36.5, 37.0, 37.9}) {
        for (int i = 1; i < 20; ++i) {
          const double phi = A.phi_rad + (B.phi_rad - A.phi_rad) * i / 20.0;
          const Eigen::Vector3d P = g.point(r, phi);
          const Eigen::Vector3d n = g.normal(r, phi);
          double h = 1e300;
          for (const PassInfo* p : {&A, &B}) {
            h = std::min(h, uncut_height(P, n, chords(*p), 0.0, static_cast<double>(p->last_pose - p->first_pose), R));
          }
          rworst = std::max(rworst, h);
        }
      }
      EXPECT_LE(rworst, target * (1.0 + 1e-6));
    }
  }
}

TEST(Plan, BadOptionsNameTheirKeys) {
  const auto part = test::gear(helicam::test::d2());
  PlanOptions o;
  EXPECT_TRUE(has_key(plan_finishing(part, test::ball(0.0), o).problems, "tool.radius_mm"));
  o.chord_tolerance_mm = 0.0;
  EXPECT_TRUE(has_key(plan_finishing(part, test::ball(0.5), o).problems, "chord_tolerance_mm"));
  o = PlanOptions{};
  o.scallop_mm = 0.0;
  EXPECT_TRUE(has_key(plan_finishing(part, test::ball(0.5), o).problems, "scallop_mm"));
  o = PlanOptions{};
  o.r_min_mm = 10.0;
  EXPECT_TRUE(has_key(plan_finishing(part, test::ball(0.5), o).problems, "r_min_mm"));
  o = PlanOptions{};
  o.linking.clearance_mm = 0.0;
  EXPECT_TRUE(has_key(plan_finishing(part, test::ball(0.5), o).problems, "linking.clearance_mm"));
  const PlanResult big = plan_finishing(part, test::ball(5.0), PlanOptions{});
  EXPECT_FALSE(big.ok);
  EXPECT_TRUE(has_key(big.problems, "tool.radius_mm"));
  // The strategies place ball contacts: a flat or bull end is refused, naming its shape.
  Tool flat = test::ball(0.5);
  flat.shape = ToolShape::Flat;
  Tool bull = test::ball(0.5);
  bull.shape = ToolShape::Bull;
  bull.corner_radius_mm = 0.2;
  for (const Tool& t : {flat, bull}) {
    const PlanResult r = plan_finishing(part, t, PlanOptions{});
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(r.path.poses.empty());
    ASSERT_EQ(r.problems.size(), 1u);
    EXPECT_EQ(r.problems.front().key, "tool.shape");
    EXPECT_EQ(r.problems.front().value, shape_name(t.shape));
    EXPECT_NE(r.problems.front().message.find("ball end mill"), std::string::npos);
  }
}

TEST(Plan, D2FinishingPlanIsFastAndLinked) {
  const auto d = helicam::test::d2();
  for (const auto& [part, R] : {std::pair{test::cam(d), 3.0}, std::pair{test::gear(d), 0.5}}) {
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult res = plan_finishing(part, test::ball(R), PlanOptions{});
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(res.ok);
    EXPECT_LT(secs, 10.0);
    const RapidCheck rc = check_rapids(part, res.path, PlanOptions{}.linking.clearance_mm);
    EXPECT_EQ(rc.violations, 0);
    RecordProperty("poses", res.stats.poses);
    std::printf("[D2 %s R=%g] passes %d poses %d screws %d linear %d cut %.0f mm, %.3f s\n",
                part.part == surface::PartKind::WaveGenerator ? "cam" : "gear", R, res.stats.passes, res.stats.poses,
                res.stats.screw_moves, res.stats.linear_moves, res.stats.pass_length_mm, secs);
  }
}

}  // namespace
}  // namespace helicam::toolpath

namespace helicam::toolpath {
namespace {

TEST(Plan, AStopRequestEndsPlanningWithCancelled) {
  const auto part = test::cam(helicam::test::d2());
  PlanOptions o;
  o.r_max_mm = 31.0;
  std::atomic<bool> stop{false};
  core::Execution execution;
  execution.stop = &stop;
  EXPECT_TRUE(plan_finishing(part, test::ball(3.0), o, execution).ok);
  stop = true;
  EXPECT_THROW((void)plan_finishing(part, test::ball(3.0), o, execution), core::Cancelled);
}

}  // namespace
}  // namespace helicam::toolpath
