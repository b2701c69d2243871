#pragma once
/// \file The planned toolpath: CL poses in the part frame and the motion between consecutive poses, either
/// a straight line or an exact screw about the part axis. All in the part frame of the part being cut
/// (z = part axis); lengths in mm, angles in radians.
///
/// Move i goes from poses[i] to poses[i + 1]. A ScrewMove is exact: it is the rigid screw
///   X(u) = Rot_z(u) X(0) + pitch u e_z,  u in [0, angle],
/// applied to the ball centre, the contact point and the tool axis (which therefore stays constant in a
/// frame that screws with the part). A post-processor whose rotary axis carries the part axis emits it as
/// one linear move in (rotary, Z) with the tool fixed in the rotating frame; any other machine samples it
/// with sample_screw() / sampled() to its own chord tolerance.

#include <cstdint>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "helicam/core/unbounded.hpp"
#include "helicam/toolpath/tool.hpp"

namespace helicam::toolpath {

/// How the tool arrives at a pose.
enum class FeedKind : std::uint8_t {
  Rapid,    ///< positioning at rapid traverse, clear of the part
  Feed,     ///< cutting at the programmed feed
  Link,     ///< feed-rate link between passes or around a junction, on or near the surface
  Plunge,   ///< approach toward the surface along the tool axis
  Retract,  ///< departure from the surface along the tool axis
};

/// Pose flags (bitwise or).
enum PoseFlag : std::uint32_t {
  kFlagNone = 0,
  kFlagCrestPivot = 1u << 0,  ///< on the pivot arc around a convex crest line (contact = the crest point)
  kFlagPencil = 1u << 1,      ///< the ball touches two flanks (root pencil point)
  kFlagTrimmed = 1u << 2,     ///< a pass end trimmed where the ball meets the opposite flank
  kFlagLeadIn = 1u << 3,      ///< on a lead-in arc
  kFlagLeadOut = 1u << 4,     ///< on a lead-out arc
  kFlagAxisLimited = 1u << 5, ///< the tool-axis policy could not meet its goal here (see the plan diagnostics)
  kFlagNoContact = 1u << 6,   ///< not touching the part (links, rapids): contact fields are meaningless
};

/// One cutter-location pose in the part frame.
struct Pose {
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();   ///< ball centre (the CL point) [mm]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       ///< unit tool axis, from the ball centre toward the holder
  Eigen::Vector3d contact_mm = Eigen::Vector3d::Zero();  ///< contact point on the exact surface [mm]
  int flank = -1;        ///< index into PartFaces::flanks of the contact; -1 when not touching
  int flank2 = -1;       ///< second flank touched at a pencil point or crest pivot, else -1
  double r_mm = 0.0;     ///< contact parameter r on `flank` [mm]
  double phi_rad = 0.0;  ///< contact parameter phi on `flank` [rad]
  FeedKind feed = FeedKind::Feed;  ///< how the tool arrives here
  int pass = -1;         ///< pass id (index into Toolpath::passes); -1 for links and rapids
  std::uint32_t flags = kFlagNone;  ///< PoseFlag bits
};

/// Straight motion: ball centre along the segment, tool axis interpolated on the great circle.
struct LinearMove {};

/// Exact screw about the part z axis (through the origin) from the move's start pose.
struct ScrewMove {
  double angle_rad = 0.0;         ///< signed rotation about +z from the start pose to the end pose [rad]
  double pitch_mm_per_rad = 0.0;  ///< axial advance per radian of rotation [mm/rad] (0: a circular arc)
};

using Move = std::variant<LinearMove, ScrewMove>;

enum class PassKind : std::uint8_t {
  Helix,   ///< contact at constant r (screw moves)
  Radial,  ///< contact at constant phi along a ruling
  Pencil,  ///< the ball in a root touching both flanks
  Ring,    ///< roughing: the CL point at constant radius once round the face (or over a wedge's arc), on a layer or riding the target
};

/// One pass: a run of consecutive poses that cut.
struct PassInfo {
  PassKind kind = PassKind::Helix;
  std::size_t first_pose = 0;  ///< index of the first pose of the pass
  std::size_t last_pose = 0;   ///< index of the last pose (inclusive)
  int flank = -1;              ///< the flank for single-flank passes; -1 for whole-face helix passes
  double r_mm = 0.0;           ///< contact radius of a helix pass [mm]
  double phi_rad = 0.0;        ///< contact angle of a radial pass [rad]
};

struct Toolpath {
  double ball_radius_mm = 0.0;  ///< the radius R of the tool the poses are planned for (a ball's, or a flat or bull end's) [mm]
  ToolShape shape = ToolShape::Ball;  ///< the end the poses are planned for
  double corner_radius_mm = 0.0;      ///< a bull end's corner radius [mm]; 0 for the other shapes
  std::vector<Pose> poses;
  std::vector<Move> moves;      ///< moves.size() == poses.size() - 1 (empty when there are no poses)
  std::vector<PassInfo> passes;
};

/// Whether a unit tool axis is the part axis +z, to 1e-9 in x and y: the only axis a flat or bull end is checked and
/// simulated with (4-axis).
bool along_part_axis(const Eigen::Vector3d& axis);

/// The CL point's height above the tool tip for the end the path is planned for [mm]: R for a ball, 0 for a flat
/// end, the corner radius for a bull nose (toolpath::corner_radius_of). Posts and simulations place the tip with it.
double cl_height_mm(const Toolpath& path);

/// The pose at parameter u of a screw that starts at `start` (exact): centre, contact and axis screwed,
/// phi advanced by u; the other fields copied.
Pose screw_pose(const Pose& start, const ScrewMove& screw, double u_rad);
/// The screw that carries `a` to `b` if one exists: same distance to the axis and rotation/lift consistent
/// within tol_mm for the centre, contact and axis; the angle is taken from the contact phi difference.
bool screw_between(const Pose& a, const Pose& b, double pitch_mm_per_rad, double tol_mm, ScrewMove& out);
/// Number of equal sub-steps for which the chords of a screw's centre path stay within chord_tolerance_mm
/// of it (sagitta of a helix of radius rho: rho du^2 / 8) and each axis step within max_axis_step_rad.
int screw_substeps(const Pose& start, const ScrewMove& screw, double chord_tolerance_mm,
                   double max_axis_step_rad = core::unbounded);
/// Intermediate poses of a screw (excluding its start, including its end), `steps` equal sub-steps.
std::vector<Pose> sample_screw(const Pose& start, const ScrewMove& screw, int steps);
/// The toolpath with every screw replaced by straight chords within chord_tolerance_mm (for controllers that
/// interpolate in the part frame, previews and checks). Pass indices are remapped.
Toolpath sampled(const Toolpath& path, double chord_tolerance_mm, double max_axis_step_rad = core::unbounded);
/// Reverses a run of poses with their moves (screws change sign); feed kinds stay with their poses.
void reverse_chain(std::vector<Pose>& poses, std::vector<Move>& moves);
/// Ball-centre length of move i, from pose i to pose i + 1 [mm]: a screw exactly (angle * sqrt(rho^2 + pitch^2)),
/// a linear move as its chord. The one definition of a move's length.
double move_length_mm(const Toolpath& path, std::size_t i);
/// Ball-centre length of the whole path [mm]: the sum of move_length_mm.
double path_length_mm(const Toolpath& path);

}  // namespace helicam::toolpath
