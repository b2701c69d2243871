#pragma once
/// \file A triangle mesh as plain data: shared vertices and index triples, counter-clockwise seen from
/// outside (outward normals by the right-hand rule). Lengths in mm, in the frame of the part it shows.

#include <array>
#include <vector>

#include <Eigen/Core>

namespace helicam::mesh {

/// Vertices and triangles. A closed mesh encloses its volume with every triangle's normal
/// (b - a) x (c - a) pointing out of the material.
struct TriMesh {
  std::vector<Eigen::Vector3d> vertices;       ///< positions [mm]
  std::vector<std::array<int, 3>> triangles;   ///< vertex indices, counter-clockwise seen from outside
};

/// Axis-aligned bounds of a mesh's vertices [mm]; min > max in every coordinate for an empty mesh.
struct BoundingBox {
  Eigen::Vector3d min{Eigen::Vector3d::Constant(1.0)};
  Eigen::Vector3d max{Eigen::Vector3d::Constant(-1.0)};
};

/// Total area of the triangles [mm^2].
double area_mm2(const TriMesh& mesh);
/// Signed enclosed volume by the divergence theorem [mm^3]: > 0 for a closed, outward oriented mesh.
double signed_volume_mm3(const TriMesh& mesh);
BoundingBox bounding_box(const TriMesh& mesh);

}  // namespace helicam::mesh
