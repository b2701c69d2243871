#pragma once
/// \file An index over a triangle mesh for one question asked very often: does the open ball of radius d about
/// a point meet the mesh (is some triangle closer than d)? It is the 3-axis gouge check of a ball centre against
/// a mesh, asked with d = R - tolerance, the tolerance above the mesh's deviation from the surface it stands
/// for (else true contacts read as gouges). Answers stop at the first triangle found. Lengths in mm.
///
/// The triangles are grouped by the direction of their normal (the cells of a cube map, normal_cells x
/// normal_cells per face), and each group has its own CGAL AABB tree (kept inside the implementation), built
/// in a frame whose z axis is the group's mean normal. A ball resting on the surface comes within d of every
/// box that stands above its triangles by more than R - d; a world-aligned box of a triangle of size h tilted by
/// beta from the axes stands about h tan(beta) above it, so near every contact a patch of ~2 pi R tan(beta) / h
/// boxes must be opened, and their number grows with the square root of the triangle count. In the aligned frame
/// the boxes stand only h times the group's normal spread above their triangles. Queries in path order are
/// fastest (neighbouring queries share the trees' nodes in cache).

#include <cstddef>
#include <memory>

#include <Eigen/Core>

#include "helicam/mesh/tri_mesh.hpp"

namespace helicam::collision {

struct BallIndexOptions {
  /// Cube-map cells per face edge for the normal groups, >= 1 (1: six groups, normals up to 54.7 deg apart; 64:
  /// cells of under 1.8 deg). Every query scans the groups' world boxes, so more cells cost where normals spread.
  int normal_cells = 64;
};

/// Owns the trees; queries are const and thread-safe. Build it once, before any parallel region.
class BallIndex {
 public:
  /// Throws core::InvalidInput for a vertex index out of range or normal_cells < 1.
  explicit BallIndex(const mesh::TriMesh& mesh, const BallIndexOptions& options = {});
  ~BallIndex();
  BallIndex(BallIndex&&) noexcept;
  BallIndex& operator=(BallIndex&&) noexcept;
  BallIndex(const BallIndex&) = delete;
  BallIndex& operator=(const BallIndex&) = delete;

  /// Whether some triangle is closer than radius_mm to centre_mm (false for radius_mm <= 0 or an empty mesh).
  bool ball_meets_mesh(const Eigen::Vector3d& centre_mm, double radius_mm) const;
  /// Normal groups (trees) built.
  std::size_t group_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helicam::collision
