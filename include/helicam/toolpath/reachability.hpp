#pragma once
/// \file Where a ball of radius R reaches on each flank, computed on the exact surfaces: at a concave root
/// the ball touches the opposite flank before it reaches the root line; the ball that touches both is the
/// pencil ball, and the material it leaves along the groove is the root residual. Part frame, mm, rad.
///
/// The offset of a helicoid S(r, phi) + R n is again screw-invariant: in cylindrical coordinates it is
/// rho(r) = sqrt(r^2 + R^2 p^2 / W^2), angle phi + delta(r) with delta = atan2(-s R p / W, r), and height
/// z(phi) + s R r / W (s = the flank's outward sign). Two flank offsets therefore meet at a given centre
/// radius rho where one radial equation per flank and one linear equation in the angle hold: the pencil
/// point is solved in closed form up to a scalar Newton step, not searched.

#include <vector>

#include <Eigen/Core>

#include "helicam/core/error.hpp"
#include "helicam/surface/part_faces.hpp"

namespace helicam::toolpath {

/// How a flank's angular band ends on one side.
enum class BandEnd {
  Root,      ///< at the pencil point of a concave root (trimmed where the ball meets the other flank)
  Crest,     ///< at a convex crest line (the ball pivots around it)
  Boundary,  ///< at the edge of a part that does not go all round
};

/// The two flanks that meet at an edge line, in increasing phi.
struct EdgeFlanks {
  int left = -1;        ///< index of the flank whose domain ends at the edge
  int right = -1;       ///< index of the flank whose domain starts there
  double phi_rad = 0.0; ///< the edge angle in the right flank's parameters
  bool convex = false;  ///< crest (true) or root (false)
};

/// Every edge between two flanks of the part, in flank order (left = flank i, right = its successor).
std::vector<EdgeFlanks> flank_edges(const surface::PartFaces& part);

/// The ball touching both flanks of a root.
struct PencilPoint {
  bool valid = false;                    ///< both contacts exist on the (unbounded) helicoids
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();  ///< ball centre [mm]
  double rho_mm = 0.0;                   ///< distance of the centre from the part axis [mm]
  double left_r_mm = 0.0;                ///< contact on the left flank: r [mm]
  double left_phi_rad = 0.0;             ///< contact on the left flank: phi, in its own parameters [rad]
  double right_r_mm = 0.0;               ///< contact on the right flank: r [mm]
  double right_phi_rad = 0.0;            ///< contact on the right flank: phi [rad]
  bool inside_domains = false;           ///< both contacts lie inside their flank domains
  double residual_mm = 0.0;              ///< distance from the root line to the ball surface [mm]
  double normal_turn_rad = 0.0;          ///< angle between the two contact normals [rad]
};

/// Offset of a flank point: the distance of S(r, .) + R n from the axis [mm].
double offset_radius_mm(const surface::HelicoidFlank& flank, double r_mm, double ball_radius_mm);
/// Inverse of offset_radius_mm in r (Newton; the map is increasing for R < W^2 / |p|).
double contact_radius_for_offset_mm(const surface::HelicoidFlank& flank, double rho_mm, double ball_radius_mm);

/// The pencil ball of root edge e whose centre lies at distance rho_mm from the axis.
PencilPoint pencil_at_center_radius(const surface::PartFaces& part, const EdgeFlanks& root, double rho_mm,
                                    double ball_radius_mm);
/// The pencil ball whose centre projects onto the root line at radius r_mm (the root point nearest the
/// centre is at r): the residual "at r".
PencilPoint pencil_at_root_radius(const surface::PartFaces& part, const EdgeFlanks& root, double r_mm,
                                  double ball_radius_mm);
/// The pencil ball whose contact on the flank `on_right ? right : left` is at radius r_mm: where a helix
/// pass at contact radius r on that flank must stop.
PencilPoint pencil_for_contact(const surface::PartFaces& part, const EdgeFlanks& root, bool on_right, double r_mm,
                               double ball_radius_mm);

/// The reachable angular band of one flank at one contact radius.
struct FlankBand {
  double r_mm = 0.0;
  double phi_begin_rad = 0.0;  ///< first reachable contact angle [rad]
  double phi_end_rad = 0.0;    ///< last reachable contact angle [rad]
  BandEnd begin_end = BandEnd::Boundary;
  BandEnd end_end = BandEnd::Boundary;
  bool empty = false;          ///< the ball reaches no point of the flank at this radius
};

/// The band of flank `flank` the ball reaches at contact radius r_mm.
FlankBand flank_band(const surface::PartFaces& part, int flank, double r_mm, double ball_radius_mm);
/// The same with the part's flank_edges() computed once by the caller (for repeated queries).
FlankBand flank_band(const surface::PartFaces& part, const std::vector<EdgeFlanks>& edges, int flank, double r_mm,
                     double ball_radius_mm);

struct ReachOptions {
  int radius_samples = 16;  ///< radii sampled across [r_inner, r_outer] for the report, >= 2
};

/// Per root line: the pencil points across the radii and the worst residual.
struct RootReach {
  EdgeFlanks edge;
  std::vector<PencilPoint> samples;  ///< pencil_at_root_radius at the sampled radii
  double max_residual_mm = 0.0;
  double min_residual_mm = 0.0;
};

/// Per flank: its reachable band at the sampled radii.
struct FlankReach {
  int flank = -1;
  std::vector<FlankBand> samples;
  bool reachable_anywhere = false;  ///< some sampled radius has a non-empty band
  bool reachable_everywhere = false;
  double min_fraction = 0.0;        ///< smallest (band width / flank width) over the samples
};

struct ReachabilityReport {
  std::vector<RootReach> roots;
  std::vector<FlankReach> flanks;
  std::vector<core::Diagnostic> problems;  ///< key "radius_mm" when the ball reaches no part of some flank
};

/// Reachability of every flank and root of the part for a ball of radius R.
ReachabilityReport reachability(const surface::PartFaces& part, double ball_radius_mm, const ReachOptions& options = {});

}  // namespace helicam::toolpath
