#pragma once
/// \file A part's surface as a VTK XML PolyData file (.vtp) that ParaView opens directly. Part frame, mm.
///
/// Points: the mesh vertices. Cells: the triangles. Cell data when the faces are given (one per triangle):
///   "face_kind" (Int32, mesh::FaceKind: 0 flank, 1 lower plane, 2 upper plane, 3 inner cylinder,
///                4 outer cylinder, 5 side start, 6 side end),
///   "flank"     (Int32, index into PartFaces::flanks, -1 for the other faces).

#include <filesystem>
#include <vector>

#include "helicam/mesh/tessellate.hpp"
#include "helicam/mesh/tri_mesh.hpp"
#include "helicam/preview/preview_options.hpp"

namespace helicam::preview {

/// Writes the mesh to `path` (.vtp) atomically. `faces` is empty or parallel to mesh.triangles.
/// Throws core::InvalidInput for a face list of the wrong length or a triangle with an index out of range,
/// core::IoError when the file cannot be written.
void write_part_vtp(const std::filesystem::path& path, const mesh::TriMesh& mesh,
                    const std::vector<mesh::FaceRef>& faces = {}, const PreviewOptions& options = {});

/// The tessellation's mesh with its faces.
void write_part_vtp(const std::filesystem::path& path, const mesh::TessellationResult& tessellation,
                    const PreviewOptions& options = {});

}  // namespace helicam::preview
