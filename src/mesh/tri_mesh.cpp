#include "helicam/mesh/tri_mesh.hpp"

#include <Eigen/Geometry>

namespace helicam::mesh {

double area_mm2(const TriMesh& mesh) {
  double sum = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    sum += 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
  }
  return sum;
}

double signed_volume_mm3(const TriMesh& mesh) {
  // Tetrahedra from a reference point inside the bounding box keep the sum well conditioned.
  const BoundingBox box = bounding_box(mesh);
  const Eigen::Vector3d o = mesh.vertices.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.5 * (box.min + box.max));
  double sum = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - o;
    const Eigen::Vector3d b = mesh.vertices[t[1]] - o;
    const Eigen::Vector3d c = mesh.vertices[t[2]] - o;
    sum += a.dot(b.cross(c));
  }
  return sum / 6.0;
}

BoundingBox bounding_box(const TriMesh& mesh) {
  BoundingBox box;
  if (mesh.vertices.empty()) return box;
  box.min = box.max = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    box.min = box.min.cwiseMin(v);
    box.max = box.max.cwiseMax(v);
  }
  return box;
}

}  // namespace helicam::mesh
