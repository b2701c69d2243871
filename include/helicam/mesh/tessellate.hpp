#pragma once
/// \file Tessellation of a part straight from its exact faces (helicoid flanks, lands, planes, cylinders)
/// to a chord tolerance. The sampling is chosen analytically from the tolerance; the deviation reached is
/// then measured on every triangle and reported. The mesh is watertight: faces that share an edge share
/// its vertices (one angular sampling for the whole part, one radial sampling per axial bound).

#include <cstddef>
#include <vector>

#include "helicam/mesh/tri_mesh.hpp"
#include "helicam/surface/part_faces.hpp"

namespace helicam::mesh {

/// Which exact face of the part a triangle approximates.
enum class FaceKind {
  Flank,          ///< a helicoid flank or land of PartFaces::flanks (index in FaceRef::flank)
  LowerPlane,     ///< the lower bound when it is a plane, normal -z (the bottom of the cam and the gear)
  UpperPlane,     ///< the upper bound when it is a plane, normal +z
  InnerCylinder,  ///< r = r_inner, normal toward the axis
  OuterCylinder,  ///< r = r_outer, normal away from the axis
  SideStart,      ///< radial plane phi = phi_begin of a part that is not a full turn, normal toward -phi
  SideEnd,        ///< radial plane phi = phi_end, normal toward +phi
};

struct FaceRef {
  FaceKind kind = FaceKind::Flank;
  int flank = -1;  ///< index into PartFaces::flanks for FaceKind::Flank, -1 otherwise
};

struct TessellationOptions {
  /// Largest allowed distance from any point of the mesh to the exact face it approximates [mm].
  double chord_tolerance_mm = 1e-3;
  /// Fraction of the tolerance the analytic sampling aims at, leaving the rest as margin [-], in (0, 1].
  double target_fraction = 0.8;
  /// Sample every triangle (centroid, edge midpoints) against its exact face and report the maximum.
  bool measure_deviation = true;
};

struct TessellationResult {
  TriMesh mesh;                        ///< closed, outward oriented
  std::vector<FaceRef> triangle_faces; ///< the exact face of each triangle, parallel to mesh.triangles
  int phi_intervals = 0;               ///< angular intervals of the part's common phi sampling
  int r_intervals_upper = 0;           ///< radial intervals of the upper bound (1 for a plane)
  int r_intervals_lower = 0;           ///< radial intervals of the lower bound (1 for a plane)
  double predicted_deviation_mm = 0.0; ///< analytic bound the sampling was chosen for [mm]
  double max_deviation_mm = 0.0;       ///< measured: largest distance of a sample point to its exact face [mm]; 0 when not measured
  FaceRef worst_face;                  ///< the face where max_deviation_mm was reached

  std::size_t triangle_count() const { return mesh.triangles.size(); }
};

/// Tessellates a closed part. The faces come from the region the part describes: its flanks (or planes) for
/// the axial bounds, the cylinders r_inner and r_outer, and the radial sides when it is not a full turn;
/// PartFaces::closing and PartFaces::edges are not consulted. Throws core::InvalidInput when the part is not a closed region the mesh
/// can follow (empty radial band or angular extent, flanks that do not cover a profile bound, upper <= lower
/// somewhere) or the options are out of range.
TessellationResult tessellate(const surface::PartFaces& part, const TessellationOptions& options = {});

}  // namespace helicam::mesh
