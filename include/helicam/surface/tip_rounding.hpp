#pragma once
/// \file Rounding of the oscillating tooth's front tip so that it fits the gear root a ball end mill leaves.
///
/// A ball of radius R cutting the gear root leaves material in the V between the flanks (MATH.md). In every
/// section across the tip line (the plane normal to the radial tip line at radius r, coordinates u = r (phi -
/// phi_tip) and z), the tooth tip must stay outside that residual: under the arc of the ball inscribed in the
/// V. A circular tip of radius >= R does; a tip defined as one profile z(phi) is stretched by r across the band,
/// so its radius varies with r. The rounding is therefore sized so that the ball-R condition holds in every
/// section from r_min to r_max, and made of short helicoid facets inscribed in the arc (chords lie inside a
/// convex arc, on the safe side), so every face stays a helicoid.

#include "helicam/drive/profile.hpp"

namespace helicam::surface {

struct TipRoundingOptions {
  double chord_tolerance_mm = 1e-4;  ///< largest gap between a facet and the arc it approximates [mm], > 0
  int check_sections = 33;           ///< radii from r_min to r_max at which the ball condition is verified
};

struct TipRounding {
  drive::AngularProfile profile;     ///< the front profile with its tip replaced by facets
  double arc_radius_mm = 0;          ///< radius of the arc in the section at r_min, where it is tightest (>= the ball radius) [mm]
  int facets = 0;                    ///< helicoid facets on the tip
  double worst_margin_mm = 0;        ///< smallest gap between the tip and the inscribed ball's arc over the checked sections [mm], >= 0
};

/// Rounds the convex tip (the vertex at z = 0 between a rising and a falling segment) of a front-end profile
/// to clear a ball of radius ball_radius_mm in every section from r_min_mm to r_max_mm. Throws
/// std::invalid_argument when the profile has no such vertex or the rounding does not fit on the flanks
/// (check with max_tip_radius_mm first).
TipRounding round_tip(const drive::AngularProfile& front, double r_min_mm, double r_max_mm, double ball_radius_mm,
                      const TipRoundingOptions& options = {});

/// Largest ball radius a rounding of this tip can clear while its facets stay on the flanks [mm].
double max_tip_radius_mm(const drive::AngularProfile& front, double r_min_mm, double r_max_mm,
                         const TipRoundingOptions& options = {});

}  // namespace helicam::surface
