#pragma once
/// \file Topological and geometric checks of a triangle mesh (done with CGAL, which stays inside the
/// implementation): polygon-mesh validity, closedness, orientation, self-intersections, volume and area.

#include <cstddef>
#include <optional>

#include "helicam/mesh/tri_mesh.hpp"

namespace helicam::mesh {

struct MeshCheckOptions {
  /// Test every pair of nearby triangles for intersection (an AABB box sweep; the costliest check).
  bool self_intersections = true;
};

struct MeshCheck {
  bool polygon_mesh = false;       ///< the triangles form a manifold, consistently oriented polygon mesh
  bool closed = false;             ///< no border edges: watertight
  bool outward_oriented = false;   ///< closed and its normals point out of the enclosed volume
  std::optional<bool> self_intersecting;  ///< empty when not checked (option off, or not a polygon mesh)
  std::size_t border_edges = 0;           ///< edges with one triangle only (0 for a closed mesh)
  std::size_t degenerate_triangles = 0;   ///< triangles with collinear or repeated vertices
  std::size_t connected_components = 0;  ///< connected pieces of the surface
  double volume_mm3 = 0.0;         ///< enclosed volume when closed, else 0 [mm^3]
  double area_mm2 = 0.0;           ///< surface area [mm^2]

  /// Closed, outward oriented, without degenerate triangles and (when checked) without self-intersections.
  bool ok() const {
    return polygon_mesh && closed && outward_oriented && degenerate_triangles == 0 && !self_intersecting.value_or(false);
  }
};

MeshCheck check_mesh(const TriMesh& mesh, const MeshCheckOptions& options = {});

}  // namespace helicam::mesh
