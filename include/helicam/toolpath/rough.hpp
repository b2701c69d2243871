#pragma once
/// \file Roughing a part's face from its blank with a vertical end mill (4-axis: the tool axis along the part
/// axis, the part turning on its rotary axis): layers from the blank's top down to the design offset by the stock
/// to leave, each cut as rings of constant CL radius around the face.
///
/// The target is the design offset by s = stock_to_leave_mm. A tool clears it exactly when the tool grown by s
/// (radius R + s, corner r + s: the same CL point) clears the design, so the lowest CL height over a point of the
/// face plane is the grown tool's drop there, T(rho, theta) (toolpath/drop_cutter.hpp, exact). On a layer whose
/// floor puts the tip at f, a ring of CL radius rho runs at the CL height
///     C(theta) = max(f + r, T(rho, theta)),
/// so the tool stands on the floor where the target is lower and rides the target where it is higher. The layers'
/// floors are spaced evenly, at most stepdown_mm apart, from the blank's top down to the lowest tip height that
/// can touch the target anywhere (the design's lowest point + s); on that last layer the tool rides the target all
/// round. Every cut therefore takes at most stepdown_mm of material along the axis, and nothing is left above the
/// target but what the grown tool cannot reach (the roots) and the cusps between rings.
///
/// Rings run from the face's outer radius to its inner radius on the first layer and back on the next, spaced
/// evenly at most the stepover apart; the part's rings and layers are joined without leaving the material: each
/// layer is entered by a helical ramp along its first ring from the previous floor (the first from entry_clearance
/// above the blank), one revolution (more if one would descend steeper than ramp_angle_rad), and the step to the
/// next ring is a straight move at the same angle. One rapid reaches the first ramp above the blank and one retract
/// leaves the last ring along the axis, where every layer has been cut.
///
/// A part over a limited angle (a tooth end's wedge, phi_begin .. phi_end; its blank ends there too) is cut the
/// same way in arcs instead of rings: each arc runs from phi_begin - m to phi_end + m, far enough that the tool
/// stands side_clearance_mm beyond the wedge's sides (sin m = (R + side_clearance) / the part's inner radius), and
/// the arcs zigzag: each starts where the previous one ended, the step to the next ring a straight move beyond the
/// side, outside the blank. A layer's ramp goes back and forth along its first arc, as many passes as keep it at
/// most ramp_angle_rad steep, and its floor pass runs back over that arc; the retract leaves beyond a side.
///
/// C is a piecewise screw (helices where the target's flank decides, circles on a floor, other curves where the end
/// rides over a crest line): each sweep (revolution or arc) is split into screw moves, halving every piece until
/// its mid and quarter points lie within half of chord_tolerance_mm of C, and consecutive pieces of the same pitch
/// are one move (a circle or one helix per flank).
/// Part frame, lengths in mm, angles in rad.

#include <vector>

#include "helicam/core/error.hpp"
#include "helicam/core/execution.hpp"
#include "helicam/core/units.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/surface/stock.hpp"
#include "helicam/toolpath/tool.hpp"
#include "helicam/toolpath/toolpath.hpp"

namespace helicam::toolpath {

struct RoughOptions {
  double stepdown_mm = 1.0;           ///< largest axial depth of a layer [mm], > 0
  double stepover_mm = 0.0;           ///< largest radial distance between rings [mm], >= 0; 0: stepover_fraction of 2R
  double stepover_fraction = 0.4;     ///< the stepover as a fraction of the tool diameter when stepover_mm = 0, in (0, 1]
  double stock_to_leave_mm = 0.2;     ///< the target is the design offset by this [mm], >= 0
  double chord_tolerance_mm = 1e-3;   ///< largest height error of a screw piece against the exact CL curve [mm], > 0
  double entry_clearance_mm = 1.0;    ///< the first ramp starts with the tip this far above the blank [mm], > 0
  double ramp_angle_rad = 3.0 * core::degree;  ///< steepest descent of a layer's ramp along the CL path [rad], in (0, pi/2)
  double side_clearance_mm = 0.5;     ///< a wedge's arcs end with the tool this far beyond its sides [mm], > 0
};

/// Problems with the options; key = the field name, no file.
std::vector<core::Diagnostic> validate(const RoughOptions& options);

/// A planned roughing and the layout it used.
struct RoughPlan {
  Toolpath path;                         ///< planned for the tool (radius, shape, corner)
  std::vector<double> layer_tip_z_mm;    ///< the tip height of each layer's floor, top first [mm]
  std::vector<double> ring_radii_mm;     ///< the CL radius of each ring, outer first [mm]
  std::vector<int> ramp_passes;          ///< per layer: the sweeps (revolutions or arcs) of its ramp, >= 1
  double stepover_mm = 0.0;              ///< the ring spacing used [mm]
  double arc_begin_rad = 0.0;            ///< the CL angles a sweep runs between: a full turn 0 .. 2 pi, a wedge's
  double arc_end_rad = core::two_pi;     ///< arcs its extent widened to clear its sides [rad]
};

/// Roughs the face of a part from `stock` (its bounding annulus' top is where the material begins): a part that
/// goes all round its axis (cam, gear) in rings, a part over a limited angle (a tooth end) in zigzag arcs. Throws
/// core::InvalidInput for bad options ("rough.<field>"), tool ("tool.<field>"; "tool.radius_mm" when the tool and
/// side clearance cannot pass beside a wedge's sides) or a blank whose top is not above the target ("stock"). Runs
/// the sweeps on execution.threads (the same path whatever their count); throws core::Cancelled when
/// execution.stop is set.
RoughPlan plan_rough(const surface::PartFaces& part, const surface::Stock& stock, const Tool& tool,
                     const RoughOptions& options = {}, const core::Execution& execution = {});

}  // namespace helicam::toolpath
