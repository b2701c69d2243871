#pragma once
/// \file What the checks found, as data: one event per offending pose (or move) and tool body, the worst
/// gouge and collision, and the smallest clearance of each body over the whole path. Part frame, mm.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "helicam/collision/gouge_checker.hpp"
#include "helicam/core/unbounded.hpp"
#include "helicam/mesh/tessellate.hpp"
#include "helicam/toolpath/tool.hpp"

namespace helicam::collision {

enum class EventKind {
  Gouge,      ///< a cutting part (ball, flute) below the exact part surface by more than the gouge tolerance
  Collision,  ///< a non-cutting body (neck, shank, holder) closer to the part than the clearance, or any body to an obstacle
};

/// One offending place of the path.
struct GougeEvent {
  EventKind kind = EventKind::Gouge;
  std::size_t pose = 0;          ///< the pose; for motion events the move's start pose (= the move index)
  bool on_move = false;          ///< the event lies on the motion from `pose` to `pose + 1`
  double move_parameter = 0.0;   ///< where on that move, in (0, 1) (fraction of its samples) [-]
  toolpath::ToolPart body = toolpath::ToolPart::End;  ///< the body that hits
  int holder_index = -1;         ///< the holder piece for body Holder, else -1
  std::string obstacle;          ///< label of the obstacle hit; empty when the part is hit
  mesh::FaceRef face;            ///< the exact part face hit (part events)
  /// How far the body reaches inside the part or obstacle [mm]: for the ball R - exact distance of its centre;
  /// for the other bodies radius - distance of their axis piece (mesh, made conservative by the mesh
  /// deviation). Negative for a collision that does not touch but stays closer than the clearance.
  double depth_mm = 0.0;
  double required_clearance_mm = 0.0;  ///< clearance the body had to keep [mm] (0 for gouges)
  Eigen::Vector3d location_mm = Eigen::Vector3d::Zero();    ///< nearest point of the part or obstacle [mm]
  Eigen::Vector3d tool_point_mm = Eigen::Vector3d::Zero();  ///< nearest point of the body's axis (ball centre) [mm]
};

/// The smallest clearance a body kept over the path: distance - radius [mm], the ball's exact.
struct BodyClearance {
  toolpath::ToolPart body = toolpath::ToolPart::End;
  bool measured = false;           ///< some place came within the report range; else min_clearance_mm is a lower bound
  double min_clearance_mm = core::unbounded;  ///< [mm]; < 0: the body is inside the part
  std::size_t pose = 0;            ///< where (pose, or move start when on_move)
  bool on_move = false;
  double move_parameter = 0.0;
};

struct GougeReport {
  std::vector<GougeEvent> events;          ///< pose events in path order, then per move; one per place and body
  std::optional<GougeEvent> worst_gouge;   ///< the deepest gouge
  std::optional<GougeEvent> worst_collision;  ///< the collision with the largest depth (smallest clearance)
  std::vector<BodyClearance> part_clearance;     ///< per body present in the tool, against the part
  std::vector<BodyClearance> obstacle_clearance; ///< per body, against the obstacles (empty without obstacles)
  std::size_t poses_checked = 0;           ///< poses of the path checked
  std::size_t motion_samples_checked = 0;  ///< intermediate positions checked on the moves (by symmetry included)
  std::size_t poses_by_symmetry = 0;       ///< of poses_checked, proved by a checked pose turned by whole periods
  std::size_t moves_by_symmetry = 0;       ///< moves proved by a checked move turned by whole periods
  double ball_sample_spacing_mm = 0.0;     ///< largest step of the end between motion samples (end_sample_spacing_mm) [mm]
  double body_sample_step_mm = 0.0;        ///< largest displacement of any body point between motion samples [mm]

  bool clean() const { return events.empty(); }
  /// The worst gouge, else the worst collision, else nullptr.
  const GougeEvent* worst() const;
  std::size_t gouge_count() const;
  std::size_t collision_count() const;
};

/// "end" (the ball, or the flat or bull end), "flute", "neck", "shank", "holder".
std::string body_name(toolpath::ToolPart part);
/// "flank 3", "inner cylinder", ...
std::string face_name(const mesh::FaceRef& face);
/// One line: "gouge: ball at pose 12 is 5.000 um inside flank 3 at (x, y, z) mm".
std::string describe(const GougeEvent& event);

}  // namespace helicam::collision
