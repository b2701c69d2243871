#include "helicam/mesh/tri_mesh.hpp"

#include <gtest/gtest.h>

namespace helicam::mesh {
namespace {

/// Axis-aligned box [0, a] x [0, b] x [0, c], outward oriented, moved by offset.
TriMesh box(double a, double b, double c, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  TriMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(offset + Eigen::Vector3d((i & 1) ? a : 0.0, (i & 2) ? b : 0.0, (i & 4) ? c : 0.0));
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TEST(TriMesh, BoxAreaVolumeAndBounds) {
  const TriMesh m = box(2.0, 3.0, 5.0);
  EXPECT_NEAR(area_mm2(m), 2.0 * (6.0 + 10.0 + 15.0), 1e-12);
  EXPECT_NEAR(signed_volume_mm3(m), 30.0, 1e-12);
  const BoundingBox bb = bounding_box(m);
  EXPECT_EQ(bb.min, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(bb.max, Eigen::Vector3d(2, 3, 5));
}

TEST(TriMesh, VolumeIsTranslationInvariantFarFromTheOrigin) {
  // Rerun on a scaled and far-moved input: the reference point inside the box keeps the sum accurate.
  const TriMesh m = box(1e-3, 2e-3, 3e-3, Eigen::Vector3d(1e5, -2e5, 3e5));
  EXPECT_NEAR(signed_volume_mm3(m), 6e-9, 1e-15);  // from the origin: error ~ 1e15 * eps = 0.1
}

TEST(TriMesh, ReversedOrientationGivesNegativeVolume) {
  TriMesh m = box(1.0, 1.0, 1.0);
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(signed_volume_mm3(m), -1.0, 1e-12);
}

TEST(TriMesh, EmptyMesh) {
  const TriMesh m;
  EXPECT_EQ(area_mm2(m), 0.0);
  EXPECT_EQ(signed_volume_mm3(m), 0.0);
  const BoundingBox bb = bounding_box(m);
  EXPECT_GT(bb.min.x(), bb.max.x());
}

}  // namespace
}  // namespace helicam::mesh
