#include "helicam/toolpath/linking.hpp"

#include <gtest/gtest.h>

#include "helicam/toolpath/plan.hpp"
#include "support.hpp"

namespace helicam::toolpath {
namespace {

int count_feed(const Toolpath& path, FeedKind kind) {
  int n = 0;
  for (const Pose& p : path.poses) n += p.feed == kind;
  return n;
}

TEST(Linking, OneWayRetractsAndRapidsClearThePart) {
  const surface::PartFaces cam = test::cam(helicam::test::d2());
  for (const ClearanceKind kind : {ClearanceKind::Plane, ClearanceKind::Cylinder}) {
    PlanOptions o;
    o.ordering = Ordering::OneWay;
    o.r_max_mm = 31.0;
    o.linking.clearance_kind = kind;
    const PlanResult r = plan_finishing(cam, test::ball(3.0), o);
    ASSERT_TRUE(r.ok);
    EXPECT_GT(count_feed(r.path, FeedKind::Rapid), 0);
    EXPECT_GT(count_feed(r.path, FeedKind::Retract), 0);
    EXPECT_GT(count_feed(r.path, FeedKind::Plunge), 0);
    const RapidCheck rc = check_rapids(cam, r.path, o.linking.clearance_mm);
    EXPECT_EQ(rc.violations, 0);
    EXPECT_GE(rc.min_gap_mm, o.linking.clearance_mm - 1e-9);
    // Every rapid starts from a retract or another rapid: never straight from the surface.
    for (std::size_t i = 1; i < r.path.poses.size(); ++i) {
      if (r.path.poses[i].feed == FeedKind::Rapid) {
        const FeedKind before = r.path.poses[i - 1].feed;
        EXPECT_TRUE(before == FeedKind::Retract || before == FeedKind::Rapid) << i;
      }
    }
  }
}

TEST(Linking, ZigZagJoinsNeighbouringPassesOnTheSurface) {
  // Single-flank passes: one way has to go back to the start of every pass, zig-zag does not.
  const surface::PartFaces cam = test::cam(helicam::test::d2());
  PlanOptions o;
  o.r_max_mm = 31.0;
  o.flanks = FlankSelection::Working;
  o.pencil_passes = false;
  const PlanResult zigzag = plan_finishing(cam, test::ball(3.0), o);
  o.ordering = Ordering::OneWay;
  const PlanResult oneway = plan_finishing(cam, test::ball(3.0), o);
  ASSERT_TRUE(zigzag.ok && oneway.ok);
  EXPECT_LT(count_feed(zigzag.path, FeedKind::Rapid), count_feed(oneway.path, FeedKind::Rapid));
  EXPECT_GT(count_feed(zigzag.path, FeedKind::Link), 0);
  EXPECT_EQ(check_rapids(cam, zigzag.path, o.linking.clearance_mm).violations, 0);
}

TEST(Linking, BadLinkOptionsNameTheirKeys) {
  const surface::PartFaces cam = test::cam(helicam::test::d2());
  PlanOptions o;
  o.linking.retract_mm = 0.0;
  const auto problems = validate(o, test::ball(3.0), cam);
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].key, "linking.retract_mm");
}

}  // namespace
}  // namespace helicam::toolpath
