#pragma once
/// \file Finishing strategies for the ball end mill and the closed forms they rest on (MATH.md, "Machining
/// with a ball end mill"): helix passes at constant contact radius (one exact screw per flank), radial
/// passes along the rulings, the crest pivot, the pencil pass along each root. Every pose is computed on
/// the exact surface: CL = S + R n. Part frame, mm, rad.

#include <vector>

#include "helicam/surface/part_faces.hpp"
#include "helicam/toolpath/reachability.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::toolpath {

enum class Strategy {
  Helix,   ///< passes at constant contact radius r, stepping r
  Radial,  ///< passes at constant contact angle phi along the rulings, stepping phi
};

enum class Ordering {
  ZigZag,  ///< alternate the direction of neighbouring passes, joined by short links on the surface
  OneWay,  ///< every pass in the same direction, retract and reposition between passes
};

enum class FlankSelection {
  All,      ///< every flank (lands included); helix passes then run across the whole face
  Working,  ///< working flanks only
  Return,   ///< return flanks only
};

/// Stepover (arc length across the feed) for a scallop height on a surface with zero cross-feed normal
/// curvature: 2 sqrt(2 R h - h^2) [mm]. Requires 0 < h <= R.
double scallop_stepover_mm(double ball_radius_mm, double scallop_mm);
/// Sub-chords across a crest pivot arc of normal turn gamma so that each chord stays within tol of the
/// arc: ceil(gamma / (2 acos(1 - tol / R))), at least 1.
int pivot_substeps(double normal_turn_rad, double ball_radius_mm, double tolerance_mm);
/// Depth a single chord across a pivot arc of normal turn gamma cuts into the crest: R (1 - cos(gamma / 2)).
double pivot_chord_gouge_mm(double normal_turn_rad, double ball_radius_mm);
/// Normal turn at the crest between the left and right flank of an edge at contact radius r [rad].
double crest_normal_turn_rad(const surface::PartFaces& part, const EdgeFlanks& crest, double r_mm);
/// Angular step of radial passes on a flank so that the arc length across passes, r_max..., stays within
/// the stepover everywhere in [r_min, r_max]: stepover / W(r_max), W = sqrt(r^2 + p^2) [rad].
double radial_step_rad(const surface::HelicoidFlank& flank, double stepover_mm, double r_max_mm);
/// n + 1 evenly spaced values from a to b with spacing <= step (n >= 1).
std::vector<double> even_steps(double a, double b, double step);

/// The exact CL pose for a contact (r, phi) on a flank (axis = part axis until a policy sets it).
Pose contact_pose(const surface::PartFaces& part, int flank, double r_mm, double phi_rad, double ball_radius_mm);

/// A run of poses with the moves between them, before linking.
struct PassChain {
  PassKind kind = PassKind::Helix;
  int flank = -1;     ///< single-flank passes; -1 for whole-face helix passes and pencil passes
  double r_mm = 0.0;  ///< helix passes: contact radius
  double phi_rad = 0.0;  ///< radial passes: contact angle
  std::vector<Pose> poses;
  std::vector<Move> moves;
};

/// Helix pass on one flank at contact radius r, over its reachable band, in +phi: one screw.
/// Empty when the band is empty.
PassChain helix_pass_on_flank(const surface::PartFaces& part, int flank, double r_mm, double ball_radius_mm);
/// Helix pass at contact radius r across every flank of a full-turn face in +phi: each flank's screw, a
/// pivot arc of pivot_substeps() chords around each crest, a link along the pencil curve at each root.
/// Starts and ends at the pencil point of the root before flank 0.
PassChain helix_pass_whole_face(const surface::PartFaces& part, double r_mm, double ball_radius_mm,
                                double chord_tolerance_mm);
/// Radial pass at contact angle phi on a flank from r_begin to r_end (either order), exact poses, the CL
/// curve subdivided until every chord's midpoint is within chord_tolerance_mm of the exact CL curve.
PassChain radial_pass(const surface::PartFaces& part, int flank, double phi_rad, double r_begin_mm, double r_end_mm,
                      double ball_radius_mm, double chord_tolerance_mm);
/// Pencil pass along a root from r_begin to r_end (root-point radii): the ball touching both flanks,
/// subdivided to the chord tolerance against the exact pencil curve.
PassChain pencil_pass(const surface::PartFaces& part, const EdgeFlanks& root, double r_begin_mm, double r_end_mm,
                      double ball_radius_mm, double chord_tolerance_mm);

}  // namespace helicam::toolpath
