#pragma once
// CGAL's AABB tree over triangles as the collision module uses it (private; included only by the module's CGAL
// translation units, gouge_checker.cpp and ball_index.cpp): the tree types, and the checker's triangle set holding
// the corners in Eigen form beside the CGAL copies the tree points into.

#include <array>
#include <cstddef>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Core>

#include "helicam/mesh/tri_mesh.hpp"

namespace helicam::collision::detail {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using TriangleIt = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleIt>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
using Node = CGAL::AABB_node<Traits>;

inline Eigen::Vector3d lo_of(const CGAL::Bbox_3& b) { return {b.xmin(), b.ymin(), b.zmin()}; }
inline Eigen::Vector3d hi_of(const CGAL::Bbox_3& b) { return {b.xmax(), b.ymax(), b.zmax()}; }

/// Triangles of one set of meshes with their CGAL copies and tree. Add every mesh, then build once.
struct TriangleSet {
  std::vector<std::array<Eigen::Vector3d, 3>> corners;
  std::vector<Triangle> cgal;
  std::vector<int> owner;  ///< obstacle index per triangle (obstacle set only)
  Tree tree;

  void add(const mesh::TriMesh& m, int owner_index) {
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d& a = m.vertices.at(static_cast<std::size_t>(t[0]));
      const Eigen::Vector3d& b = m.vertices.at(static_cast<std::size_t>(t[1]));
      const Eigen::Vector3d& c = m.vertices.at(static_cast<std::size_t>(t[2]));
      corners.push_back({a, b, c});
      cgal.emplace_back(K::Point_3(a.x(), a.y(), a.z()), K::Point_3(b.x(), b.y(), b.z()),
                        K::Point_3(c.x(), c.y(), c.z()));
      owner.push_back(owner_index);
    }
  }
  void build() {
    if (cgal.empty()) return;
    tree.insert(cgal.cbegin(), cgal.cend());
    tree.build();
  }
  std::size_t index(const Primitive& p) const { return static_cast<std::size_t>(p.id() - cgal.cbegin()); }
};

}  // namespace helicam::collision::detail
