#pragma once
/// \file The machine-neutral move layer between planner and post-processor (the idea of LinuxCNC's
/// canonical machining commands): a typed list of rapids, straight feeds, exact screw feeds, tool changes,
/// spindle, coolant, dwell and comments. Positions are the tool tip and tool axis in the part frame
/// (z = part axis), lengths in mm, angles in radians.

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "helicam/toolpath/toolpath.hpp"

namespace helicam::post {

/// The controlled point and direction of the tool in the part frame.
struct ToolPose {
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Zero();  ///< tool tip (CL point - cl_height * axis; a ball's bottom) [mm]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit tool axis, tip toward holder
};

/// Positioning at rapid traverse to `to`.
struct Rapid {
  ToolPose to;
  int pose_index = -1;  ///< index of the toolpath pose reached (-1: not from the toolpath)
};

/// Straight feed to `to`: ball centre on the segment, tool axis on the great circle.
struct LinearFeed {
  ToolPose to;
  double feed_mm_per_min = 0.0;  ///< programmed feed of the ball centre [mm/min]
  int pose_index = -1;           ///< index of the toolpath pose reached
};

/// Exact screw feed about the part z axis from the previous position: X(u) = Rot_z(u) X0 + pitch u e_z.
struct ScrewFeed {
  ToolPose to;                    ///< end of the screw (redundant with angle and pitch, kept for checks)
  double angle_rad = 0.0;         ///< signed rotation about +z [rad]
  double pitch_mm_per_rad = 0.0;  ///< axial advance per radian [mm/rad]
  double feed_mm_per_min = 0.0;   ///< programmed feed of the ball centre [mm/min]
  int pose_index = -1;            ///< index of the toolpath pose reached
};

/// Circular feed with the tool axis held: the tool tip turns by angle_rad about the line through centre_mm
/// along normal (right hand), X(u) = c + Rot(normal, u) (X(0) - c). A crest pivot, where the ball rolls about
/// the crest line, is one such move.
struct ArcFeed {
  ToolPose to;                                         ///< end of the arc (redundant with the angle, kept for checks)
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero(); ///< a point of the rotation line (tip circle centre) [mm]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit direction of the rotation line
  double angle_rad = 0.0;                              ///< signed rotation about normal [rad], |angle| < pi
  double feed_mm_per_min = 0.0;                        ///< programmed feed of the ball centre [mm/min]
  int pose_index = -1;                                 ///< index of the toolpath pose reached
  int chords = 1;                                      ///< toolpath moves (chords) the arc passes through exactly
};

struct ToolChange {
  int tool_number = 1;         ///< pocket / offset number (T and H words)
  double length_mm = 0.0;      ///< tool length from the gauge line to the tip [mm] (informative)
  double radius_mm = 0.0;      ///< tool radius R [mm] (informative)
  std::string name;            ///< tool name for comments
};

struct Spindle {
  double rpm = 0.0;        ///< spindle speed [1/min]; 0 stops the spindle
  bool clockwise = true;   ///< M3 (true) or M4
};

enum class CoolantMode { Off, Flood, Mist };
struct Coolant {
  CoolantMode mode = CoolantMode::Off;
};

struct Dwell {
  double seconds = 0.0;  ///< dwell time [s]
};

struct Comment {
  std::string text;
};

using CanonMove = std::variant<Rapid, LinearFeed, ScrewFeed, ArcFeed, ToolChange, Spindle, Coolant, Dwell, Comment>;

/// A canonical move list and the height that relates the tool tip and the CL point.
struct MoveList {
  double cl_height_mm = 0.0;  ///< the CL point's height above the tip (toolpath::cl_height_mm) [mm]: CL = tip + h * axis
  std::vector<CanonMove> moves;
};

/// Feeds and spindle for to_moves(). The feed policy: links at the cutting feed, plunges and retracts at half of
/// it, unless given.
struct MoveSettings {
  double feed_mm_per_min = 1000.0;      ///< cutting feed (FeedKind::Feed) [mm/min]
  std::optional<double> link_feed_mm_per_min;    ///< feed of links [mm/min]; none: feed_mm_per_min
  std::optional<double> plunge_feed_mm_per_min;  ///< feed of plunges and retracts [mm/min]; none: feed_mm_per_min / 2
  double spindle_rpm = 10000.0;         ///< spindle speed [1/min]
  int tool_number = 1;                  ///< T / H number
  double tool_length_mm = 0.0;          ///< tool length [mm] (used by machines with tool_length = "post")
  std::string tool_name;                ///< tool name for comments
  CoolantMode coolant = CoolantMode::Flood;  ///< coolant during the cut
};

/// The toolpath as canonical moves: tool change, spindle and coolant on, one motion per toolpath move
/// (screws kept exact), coolant and spindle off. The first pose is reached by a Rapid. A crest pivot (the
/// poses flagged toolpath::kFlagCrestPivot between two poses with the same contact point and tool axis, every
/// ball centre at the ball radius from that point) becomes one ArcFeed through all its poses, exact.
MoveList to_moves(const toolpath::Toolpath& path, const MoveSettings& settings = {});

/// The planned tool pose along a screw from `from` at parameter u in [0, angle] (exact).
ToolPose screw_at(const ToolPose& from, double pitch_mm_per_rad, double u_rad);
/// The planned tool pose along an arc from `from` at parameter u in [0, angle] (exact).
ToolPose arc_at(const ToolPose& from, const Eigen::Vector3d& centre_mm, const Eigen::Vector3d& normal, double u_rad);
/// The planned tool pose along a straight feed at t in [0, 1]: centre linear, axis on the great circle.
/// cl_height_mm: the CL point's height above the tip (the CL point moves on the straight line).
ToolPose linear_at(const ToolPose& from, const ToolPose& to, double cl_height_mm, double t);

}  // namespace helicam::post
