// BallIndex: early-exit ball queries against the plain nearest-triangle distance, dropped balls, contracts.

#include "helicam/collision/ball_index.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "collision_test_support.hpp"
#include "helicam/core/error.hpp"
#include "helicam/toolpath/drop_cutter.hpp"

namespace helicam::collision {
namespace {

using testing::d2_gear;
using Vec = Eigen::Vector3d;

/// Points around the D2 gear (steep flanks, 40 teeth, cylinders, bottom: normals in every direction).
std::vector<Vec> points_around_gear(int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> radius(26.0, 49.0), angle(-3.14159, 3.14159), height(-12.0, 9.0);
  std::vector<Vec> out;
  for (int i = 0; i < n; ++i) {
    const double r = radius(rng), a = angle(rng);
    out.emplace_back(r * std::cos(a), r * std::sin(a), height(rng));
  }
  return out;
}

TEST(BallIndex, AnswersAsTheNearestTriangleDistanceSays) {
  const auto& g = d2_gear();
  for (const int cells : {1, 16, 64}) {
    BallIndexOptions o;
    o.normal_cells = cells;
    const BallIndex index(g.mesh.mesh, o);
    EXPECT_GE(index.group_count(), 6u);
    int i = 0;
    for (const Vec& p : points_around_gear(300)) {
      const double d = g.checker->mesh_distance_to_part(p);  // one world-aligned tree, nearest triangle
      EXPECT_TRUE(index.ball_meets_mesh(p, d * (1.0 + 1e-9) + 1e-12)) << "cells " << cells << " point " << i;
      EXPECT_FALSE(index.ball_meets_mesh(p, d * (1.0 - 1e-9))) << "cells " << cells << " point " << i;
      ++i;
    }
  }
}

TEST(BallIndex, DroppedBallsClearTheMeshByItsDeviationAndDeeperOnesDoNot) {
  const auto& g = d2_gear();
  const BallIndex index(g.mesh.mesh);
  const double R = 0.5;
  toolpath::Tool ball;
  ball.radius_mm = R;
  const double tol = 2.0 * g.checker->mesh_deviation_mm();
  for (int i = 0; i < 400; ++i) {
    const double a = 0.0037 * i;
    const auto c = toolpath::drop_cutter(g.part, 37.0 * std::cos(a), 37.0 * std::sin(a), ball);
    ASSERT_TRUE(c.has_value());
    EXPECT_FALSE(index.ball_meets_mesh(c->center_mm, R - tol)) << i;
    // 2 tol deeper along the contact normal: the mesh, within tol / 2 of the face, is nearer than R - tol.
    const Vec n = (c->center_mm - c->contact_mm).normalized();
    EXPECT_TRUE(index.ball_meets_mesh(c->center_mm - 2.0 * tol * n, R - tol)) << i;
  }
}

TEST(BallIndex, EmptyMeshAndZeroRadiusMeetNothing) {
  const BallIndex empty(mesh::TriMesh{});
  EXPECT_EQ(empty.group_count(), 0u);
  EXPECT_FALSE(empty.ball_meets_mesh(Vec::Zero(), 1e9));
  const BallIndex index(d2_gear().mesh.mesh);
  EXPECT_FALSE(index.ball_meets_mesh(Vec(37.0, 0.0, 3.0), 0.0));
}

TEST(BallIndex, BrokenInputIsRejected) {
  mesh::TriMesh m;
  m.vertices = {Vec(0, 0, 0), Vec(1, 0, 0), Vec(0, 1, 0)};
  m.triangles = {{0, 1, 3}};
  EXPECT_THROW(BallIndex{m}, core::InvalidInput);
  m.triangles = {{0, 1, 2}};
  BallIndexOptions o;
  o.normal_cells = 0;
  EXPECT_THROW(BallIndex(m, o), core::InvalidInput);
}

}  // namespace
}  // namespace helicam::collision
