#pragma once
// Exact distance from a point to one face of a part, from the part description alone.

#include <Eigen/Core>

#include "helicam/mesh/tessellate.hpp"
#include "helicam/surface/part_faces.hpp"

namespace helicam::collision::detail {

struct FaceDistance {
  /// false: the nearest point of the unbounded surface lies outside the bounded face, so the face's nearest
  /// point is on its boundary, which belongs to a neighbouring face (flank edges, plane rims) whose own
  /// exact distance covers it. Flanks are always valid (their closest point includes the domain edges).
  bool valid = false;
  double distance_mm = 0.0;
  double signed_distance_mm = 0.0;  ///< along the face's outward normal; meaningful when interior
  bool interior = false;            ///< the nearest point is inside the face (the sign is reliable)
  Eigen::Vector3d point_mm = Eigen::Vector3d::Zero();
};

FaceDistance exact_face_distance(const surface::PartFaces& part, const mesh::FaceRef& face, const Eigen::Vector3d& q);

}  // namespace helicam::collision::detail
