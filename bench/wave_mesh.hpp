#pragma once
/// \file The benchmark's mesh: the upward flanks of a full-turn part over one angular sector (for the cam one
/// wave), as a regular (r, phi) grid of nearly square cells split into two triangles each, with vertices on the
/// exact flanks, rounded to float as a binary STL stores them, so the STL file and the mesh checked here are the
/// same triangles. The crest and root lines of the sector are grid columns. Lengths in mm, angles in rad.

#include <cstddef>

#include "helicam/mesh/tessellate.hpp"
#include "helicam/surface/part_faces.hpp"

namespace helicam::bench {

struct WaveMeshOptions {
  double phi_begin_rad = 0.0;          ///< sector start [rad]
  double phi_end_rad = 0.0;            ///< sector end [rad], > phi_begin_rad, at most a full turn later
  std::size_t target_triangles = 20000;  ///< about this many triangles (2 per cell), >= 2
  std::size_t deviation_samples = 100000;  ///< triangles sampled for the measured deviation (evenly spread)
};

/// The sector's mesh with the flank of every triangle (FaceKind::Flank), and its measured deviation: the largest
/// exact distance (HelicoidFlank::closest_point) from a sampled triangle's centroid and edge midpoints to its flank.
/// Throws std::invalid_argument for a part that is not a full turn or a sector without flanks.
mesh::TessellationResult wave_mesh(const surface::PartFaces& part, const WaveMeshOptions& options);

/// Index of the upward flank of a full-turn part that holds angle phi, and phi in that flank's parameters
/// (shifted by whole turns); -1 when none does.
int flank_at(const surface::PartFaces& part, double& phi_rad);

}  // namespace helicam::bench
