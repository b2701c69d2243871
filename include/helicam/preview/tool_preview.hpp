#pragma once
/// \file The tool's shape at chosen poses as a VTK XML PolyData surface (.vtp): the surface of revolution of
/// toolpath::envelope() (the end: a ball, or a flat bottom disc with a bull nose's torus corner; flutes, neck, shank,
/// holder pieces, with the shoulders between them and a cap on top), its tip at centre - r axis (r:
/// toolpath::corner_radius_of, R for a ball), its axis along the pose's axis. Part frame, mm.
///
/// Cell data (one per triangle):
///   "tool_part"    (Int32) toolpath::ToolPart: 0 end, 1 flute, 2 neck, 3 shank, 4 holder
///   "holder_index" (Int32) index in Tool::holder for holder cells, else -1
///   "pose"         (Int64) the toolpath pose the copy stands at

#include <cstddef>
#include <filesystem>
#include <vector>

#include "helicam/preview/preview_options.hpp"
#include "helicam/toolpath/tool.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::preview {

/// Writes one copy of the tool per pose index in `poses` to `path` (.vtp) atomically. Throws
/// core::InvalidInput for an invalid tool (toolpath::validate), a pose index out of range or options out of
/// range; core::IoError when the file cannot be written.
void write_tool_vtp(const std::filesystem::path& path, const toolpath::Tool& tool,
                    const toolpath::Toolpath& toolpath, const std::vector<std::size_t>& poses,
                    const PreviewOptions& options = {});

/// Number of triangles of one copy of the tool at these options (for tests and size estimates).
std::size_t tool_triangle_count(const toolpath::Tool& tool, const PreviewOptions& options = {});

}  // namespace helicam::preview
