#pragma once
/// \file A PNG picture of a job's parts, toolpaths and tools rendered off screen with VTK (OpenGL on an X
/// display: under Xvfb when there is no screen). The camera looks at the parts from above at an angle and
/// fits them; the toolpath is coloured by a chosen point or cell array of toolpath_preview.hpp.
///
/// The first render opens one connection to $DISPLAY and keeps it for the life of the process (Xvfb resets
/// whenever its last client leaves, and VTK aborts on a window opened during that reset). Renders are
/// serialized: calls from several threads wait for each other.

#include <filesystem>
#include <string>
#include <vector>

#include "helicam/preview/job_preview.hpp"
#include "helicam/preview/preview_options.hpp"

namespace helicam::preview {

struct RenderOptions {
  int width_px = 1024;   ///< image width [px], in [16, 8192]
  int height_px = 768;   ///< image height [px], in [16, 8192]
  /// Toolpath array to colour by, cell data first, then point data (toolpath_preview.hpp: "feed_kind", "pass",
  /// "move_kind", "flank", "contact_r_mm", "contact_phi_rad", "gouge", "collision", "clearance_mm", ...).
  std::string color_by = "feed_kind";
  int operation = -1;    ///< index in JobPreview::operations to show; -1: all of them
  bool show_rapids = true;  ///< draw rapid moves too
  bool show_tools = true;   ///< draw the tools at their poses
  bool show_legend = true;  ///< draw a colour legend of color_by (one swatch per value for integral arrays)
  double elevation_rad = 0.6;  ///< view direction above the xy plane [rad], in (0, pi/2]
  double azimuth_rad = -0.9;   ///< view direction around +z, from +x [rad]
  double line_width_px = 2.0;  ///< toolpath line width [px], > 0
  PreviewOptions sampling;     ///< display sampling of screws and tools
};

/// What the render cost.
struct RenderStats {
  double seconds = 0.0;  ///< wall time of building, rendering and writing [s]
  std::size_t toolpath_points = 0;  ///< toolpath points drawn
};

/// True when an X display can be opened ($DISPLAY set and its server answers).
bool display_available();

/// Renders the job to `png` atomically. Throws core::IoError when no X display is available (the message
/// says to run under xvfb-run -a -s "-screen 0 1024x768x24" <command>) or the file cannot be written;
/// core::InvalidInput for options out of range or a color_by array the toolpath does not have.
RenderStats render_png(const std::filesystem::path& png, const JobPreview& job, const RenderOptions& options = {});

/// The pictures of render_operation_pngs(), in operation order.
struct OperationPictures {
  std::vector<std::filesystem::path> files;  ///< <dir>/<stem>_<operation>.png (names as file_name_part())
  std::vector<RenderStats> stats;            ///< per picture
};

/// One picture per operation (all parts, that operation's toolpath and tool), otherwise as render_png();
/// options.operation is ignored. Throws as render_png(), and core::InvalidInput for a stem that is not a
/// plain file name.
OperationPictures render_operation_pngs(const std::filesystem::path& dir, const std::string& stem,
                                        const JobPreview& job, const RenderOptions& options = {});

}  // namespace helicam::preview
