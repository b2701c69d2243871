#pragma once
/// \file Options shared by every preview writer: how finely screws and the tool are sampled for display and
/// how the VTK XML files are encoded. Lengths in mm, angles in radians.

namespace helicam::preview {

struct PreviewOptions {
  /// Chord tolerance to which screw moves are sampled into straight segments for display [mm], > 0.
  double display_chord_mm = 0.01;
  /// Largest tool-axis rotation between two display samples of a screw [rad], > 0.
  double display_axis_step_rad = 0.05;
  /// Facets around the tool axis of the tool's surface of revolution [-], >= 3.
  int tool_segments = 48;
  /// Latitude intervals of a full quarter of the ball or of a bull nose's corner (tip to equator) [-], >= 1.
  int ball_intervals = 12;
  /// Binary (appended, zlib-compressed) data when true; ASCII data, readable in a text editor, when false.
  bool binary = true;
};

}  // namespace helicam::preview
