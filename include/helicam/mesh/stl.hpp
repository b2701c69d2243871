#pragma once
/// \file Binary STL: 80-byte header, uint32 triangle count, 50 bytes per triangle (float normal, three
/// float vertices, uint16 attribute = 0), little-endian. Coordinates are rounded to float on writing.

#include <filesystem>
#include <string_view>

#include "helicam/mesh/tri_mesh.hpp"

namespace helicam::mesh {

/// Writes the mesh atomically (temporary file, then rename). The header holds "helicam" and solid_name
/// (cut to fit 80 bytes); it never starts with "solid", which readers take for ASCII STL.
/// Throws core::IoError when the file cannot be written, core::InvalidInput for a triangle index out of range.
void write_stl(const TriMesh& mesh, const std::filesystem::path& path, std::string_view solid_name);

/// Reads a binary STL, merging vertices whose three float coordinates are bit-identical (distinct vertices
/// that round to the same float merge too). Throws core::IoError when the file cannot be read and
/// core::InvalidInput naming the file when it is truncated, its triangle count does not match its size,
/// or a coordinate is not finite.
TriMesh read_stl(const std::filesystem::path& path);

}  // namespace helicam::mesh
