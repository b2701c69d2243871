#pragma once
// The D2 gear with its tessellation and checker, built once per test program, and pose helpers.

#include <cmath>
#include <memory>

#include <Eigen/Core>

#include "../support/designs.hpp"
#include "helicam/collision/gouge_checker.hpp"
#include "helicam/mesh/tessellate.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/toolpath/reachability.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::collision::testing {

struct GearFixture {
  surface::PartFaces part;
  mesh::TessellationResult mesh;
  std::unique_ptr<GougeChecker> checker;
};

/// D2 gear (U 2, z_E 40, lambda 0.7, h 6, R_f 30, R_a 45) at the default mesh tolerance (1 um).
inline const GearFixture& d2_gear() {
  static const GearFixture fixture = [] {
    GearFixture f;
    f.part = surface::end_face_gear_faces(test::d2());
    f.mesh = mesh::tessellate(f.part);
    f.checker = std::make_unique<GougeChecker>(f.part, f.mesh);
    return f;
  }();
  return fixture;
}

/// First flank of the given kind.
inline int first_flank(const surface::PartFaces& part, drive::FlankKind kind) {
  for (std::size_t i = 0; i < part.flanks.size(); ++i) {
    if (part.flanks[i].kind == kind) return static_cast<int>(i);
  }
  return -1;
}

/// An edge between two flanks whose angles meet without a 2 pi wrap.
inline toolpath::EdgeFlanks edge_of(const surface::PartFaces& part, bool convex) {
  for (const toolpath::EdgeFlanks& e : toolpath::flank_edges(part)) {
    const auto& l = part.flanks[static_cast<std::size_t>(e.left)].surface;
    const auto& r = part.flanks[static_cast<std::size_t>(e.right)].surface;
    if (e.convex == convex && std::abs(l.domain.phi_max_rad - r.domain.phi_min_rad) < 1e-12) return e;
  }
  return {};
}

/// A pose whose ball touches flank f at (r, phi) from offset R + extra along the outward normal, axis +z.
inline toolpath::Pose pose_on(const surface::PartFaces& part, int f, double r, double phi, double R,
                              double extra_mm = 0.0) {
  const surface::HelicoidFlank& s = part.flanks[static_cast<std::size_t>(f)].surface;
  toolpath::Pose p;
  p.contact_mm = s.point(r, phi);
  p.center_mm = p.contact_mm + (R + extra_mm) * s.normal(r, phi);
  p.axis = Eigen::Vector3d::UnitZ();
  p.flank = f;
  p.r_mm = r;
  p.phi_rad = phi;
  return p;
}

inline toolpath::Toolpath path_of(std::vector<toolpath::Pose> poses, double R) {
  toolpath::Toolpath t;
  t.ball_radius_mm = R;
  t.poses = std::move(poses);
  t.moves.assign(t.poses.empty() ? 0 : t.poses.size() - 1, toolpath::LinearMove{});
  return t;
}

}  // namespace helicam::collision::testing
