#pragma once
/// \file Material-removal simulation on a height field over the part's face plane, and the deviation of the
/// simulated surface from the exact design surface. The machined faces of the cam and the gear are height
/// fields z(x, y) over the annulus R_f <= r <= R_a, so a grid of vertical dexels in the part frame holds the
/// stock exactly at each cell centre. The tool cuts with its real shape: the ball, and the flute, neck and
/// shank cylinders above it along its (possibly tilted) axis. Part frame, mm.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "helicam/core/execution.hpp"
#include "helicam/surface/part_faces.hpp"
#include "helicam/surface/stock.hpp"
#include "helicam/toolpath/tool.hpp"

namespace helicam::verify {

/// Where the tool is: ball centre and unit tool axis (toward the holder), in the part frame.
struct ToolPosition {
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

/// A rectangle of the face plane [mm].
struct Region {
  double x_min_mm = 0.0, x_max_mm = 0.0, y_min_mm = 0.0, y_max_mm = 0.0;
};

/// Most cells of one simulation grid (8 bytes each: 400 MB); make_stock refuses a finer grid.
inline constexpr double kMaxCells = 50e6;

struct SimulationOptions {
  double cell_mm = 0.02;              ///< grid spacing [mm], > 0
  std::optional<Region> region;       ///< simulate only this part of the face; default: the whole annulus
  double stock_allowance_mm = 0.05;   ///< stock above the design surface before finishing (vertical) [mm], > 0
  /// Use the face's rotational symmetry (see cut); false computes every cell from every position (the reference
  /// the tests compare with).
  bool use_symmetry = true;
  /// Measure what each position removes (CutStats: cutting positions, axial depth of cut): every position then cuts
  /// every cell in the given order (no symmetry), and cut keeps a byte per position and thread.
  bool measure_engagement = false;
};

/// The stock: heights at cell centres over the square that holds the annulus; cells outside the annulus
/// are not simulated. Only the heights are stored (8 bytes per cell): what the design is under a cell, design_at
/// computes from the part, the same every time.
struct HeightField {
  double x0_mm = 0.0, y0_mm = 0.0;  ///< centre of cell (0, 0) [mm]
  double cell_mm = 0.0;
  int nx = 0, ny = 0;
  std::vector<double> z_mm;         ///< row-major (iy * nx + ix); NaN outside the part's face

  /// Index, in x and in y, of the cell on the part axis when the grid is centred on it (nx = ny = 2 axis_cell + 1;
  /// the cell centres are then exact multiples of the cell, so a rotation by 90° maps them onto each other
  /// exactly); -1 for a grid over a region.
  int axis_cell = -1;

  double x_of(int ix) const { return axis_cell >= 0 ? (ix - axis_cell) * cell_mm : x0_mm + ix * cell_mm; }
  double y_of(int iy) const { return axis_cell >= 0 ? (iy - axis_cell) * cell_mm : y0_mm + iy * cell_mm; }
  Eigen::Vector2d center_of(int ix, int iy) const { return {x_of(ix), y_of(iy)}; }
};

/// The design under a point of the face plane.
struct CellDesign {
  double z_mm = 0.0;      ///< exact design height [mm]
  double normal_z = 1.0;  ///< z component of the design's unit normal (converts a height to a normal deviation)
  int flank = -1;         ///< index of the design flank under the point (into part.flanks)
};

/// The design of a part's face (its upper bound) under the point xy of the face plane, or nothing when xy lies
/// outside the face (radius or angle). Throws core::InvalidInput when the part's face is not a height field over a
/// flat bottom (as make_stock).
std::optional<CellDesign> design_at(const surface::PartFaces& part, const Eigen::Vector2d& xy_mm);

/// Builds the stock of a part's face: design height plus the allowance on every cell of the annulus, on
/// execution.threads; throws core::Cancelled when execution.stop is set.
HeightField make_stock(const surface::PartFaces& part, const SimulationOptions& options = {},
                       const core::Execution& execution = {});

/// The blank of a part's face on make_stock's grid: every cell of the face at the top of `stock` there (an annulus'
/// top; an offset stock's column top, surface::offset_column). The model holds the face's cells only, as make_stock's
/// (a blank wider than the face is material this model does not see). Throws core::InvalidInput for a stock that
/// does not hold the part (keys "stock.<field>") and as make_stock.
HeightField make_blank(const surface::PartFaces& part, const surface::Stock& stock, const SimulationOptions& options = {},
                       const core::Execution& execution = {});

/// A material model of the part's face carried to the grid `options` gives (make_stock's): each cell of the face gets
/// the bilinear interpolation of the model's four cells around it (at the face's rim, over those inside the face; where
/// none is, the highest of the model's face cells within two cells). A cell centre the model shares keeps its height. Exact where the model is planar between its cell
/// centres; elsewhere within the model's own resolution. Throws core::InvalidInput as make_stock, and for a model
/// that does not cover the face.
HeightField resample(const HeightField& model, const surface::PartFaces& part, const SimulationOptions& options = {},
                     const core::Execution& execution = {});

/// What cut did: the symmetry it used (the proof's assumption, checked on the stock and the positions).
struct CutStats {
  int symmetry_order = 1;              ///< 1: every cell from every position; 2 or 4: a half or a quarter, copied round
  std::size_t periodic_positions = 0;  ///< positions whose rotations by 360°/order are positions too (cut one g-th)
  std::size_t other_positions = 0;     ///< positions that cut every cell (all of them when the order is 1)
  /// With SimulationOptions::measure_engagement (every position cuts in the given order): the positions that removed
  /// material, and the deepest removal at one cell by one position (the axial depth of cut) [mm]; 0 without.
  std::size_t cutting_positions = 0;
  double max_axial_engagement_mm = 0.0;
  /// With measure_engagement: the widest cut of a sideways step (the width, across the step, of the cells it cut, plus
  /// a cell: 2R in a full slot, to a cell) [mm], the deepest straight plunge (a run of cutting steps that descend
  /// within 5° of the tool axis, their descent summed) [mm], and the steepest descent of a cutting step (from the face
  /// plane: 90° straight down) [rad]; 0 without.
  double max_radial_engagement_mm = 0.0;
  double max_plunge_mm = 0.0;
  double steepest_descent_rad = 0.0;
};

/// Cuts the stock with the tool at every position (the positions must be close enough that the ball's
/// sweep between them is represented: see motion_step_mm). Runs on execution.threads, deterministic whatever
/// their count; counts the positions simulated in execution.work; throws core::Cancelled within a fraction of a
/// second of execution.stop being set (the stock is then partly cut).
/// With options.use_symmetry, on a grid centred on the part axis (make_stock's grid of the whole face) whose stock
/// is the same, to 1 pm, after a rotation by 180° or 90° (a face of an even number of periods, or of a multiple
/// of 4), the positions whose rotations are positions too (to 1 pm; the passes around the face) cut one half or
/// one quarter of the cells and the result is copied round; every other position then cuts every cell. The result
/// is the full computation's to 1 pm.
/// The positions are taken by value (move them in: the symmetry reorders them in place).
CutStats cut(HeightField& stock, const toolpath::Tool& tool, std::vector<ToolPosition> positions,
             const SimulationOptions& options = {}, const core::Execution& execution = {});

/// How deep the tool at each position would cut into the stock as it stands, without cutting it: per position the
/// deepest material above the tool at one cell (0: clear of the stock) [mm]. For the moves that must not cut (rapids).
/// Refuses the tool and positions as cut; runs on execution.threads, the same figures whatever their count.
std::vector<float> penetration(const HeightField& stock, const toolpath::Tool& tool,
                               std::span<const ToolPosition> positions, const core::Execution& execution = {});

/// Largest spacing of positions along a move for which the sweep between them leaves at most max_error_mm
/// of false material under a ball of radius R: sqrt(8 R e) [mm].
double motion_step_mm(double ball_radius_mm, double max_error_mm);

/// How a simulated surface stands on the design offset by `offset_mm` (a roughing's target): every cell's exact
/// distance to the design (negative below it) minus the offset. Rows on the threads, merged in row order.
struct TargetDeviation {
  double min_mm = 0.0;                                   ///< the lowest cell (of those cut): < 0 below the target [mm]
  Eigen::Vector2d min_xy = Eigen::Vector2d::Zero();      ///< where [mm]
  double max_mm = 0.0;                                   ///< the most material left above the target [mm]
  Eigen::Vector2d max_xy = Eigen::Vector2d::Zero();      ///< where [mm]
  double mean_mm = 0.0;                                  ///< mean over the face's cells [mm]
  std::size_t cells = 0;                                 ///< cells of the face measured
  std::vector<float> deviation_mm;                       ///< per cell (NaN outside the face) [mm]
};

/// The deviation of a simulated face from its target. The distance is exact: closest points on the cell's design
/// flank and its two neighbours either side. With `cut_from` (the field's heights before an operation, per cell), the
/// lowest cell is sought among the cells the operation lowered (by more than 1 um): what it cut below the target, not what
/// an earlier operation left there; 0 when it lowered none. Throws core::InvalidInput as design_at, and for a
/// `cut_from` of another size.
TargetDeviation deviation_from_target(const HeightField& field, const surface::PartFaces& part, double offset_mm,
                                      const std::vector<float>* cut_from = nullptr,
                                      const core::Execution& execution = {});

/// Deviation of the simulated surface from the design, measured along the design normal at each cell:
/// d = (z_sim - z_design) n_z; > 0 material left, < 0 gouge.
struct DeviationReport {
  double max_gouge_mm = 0.0;         ///< deepest cut below the design (>= 0; 0: none) [mm]
  double max_scallop_mm = 0.0;       ///< most material left inside the reachable band [mm]
  double mean_scallop_mm = 0.0;      ///< mean material left inside the band [mm]
  double max_outside_band_mm = 0.0;  ///< most material left in the root regions (selected flanks and radii, outside
                                     ///< the band), capped by the allowance [mm]
  Eigen::Vector2d max_outside_band_xy = Eigen::Vector2d::Zero();  ///< where the most of it is [mm]
  bool outside_band_capped = false;  ///< some root cell was never cut: the residual there is >= the allowance
  std::size_t cells = 0;             ///< cells compared
  std::size_t band_cells = 0;        ///< cells inside the reachable band
  std::size_t uncut_band_cells = 0;  ///< cells of the band the tool never touched
  double uncut_band_area_mm2 = 0.0;  ///< their area [mm^2]
  Eigen::Vector2d worst_gouge_xy = Eigen::Vector2d::Zero();  ///< where the deepest gouge is [mm]
  std::vector<float> deviation_mm;   ///< per cell (NaN outside), for display
};

/// What a cell is for the report.
enum class CellRegion : std::uint8_t {
  Ignored,  ///< not part of the operation (another flank, outside its radii)
  Band,     ///< the ball can reach the design surface here: scallop and uncut area are measured
  Root,     ///< on a selected flank and radius but beyond the band: the material the ball must leave
};

/// Per cell its region (the caller derives it, e.g. verify::reachable_band). Empty: every cell is Band.
/// `part` is the part the stock was made of (make_stock). A cell cut below the design is measured exactly: the
/// distance from the simulated point to the nearest of the flank under it and its two neighbours (near a convex
/// crest the vertical depth times one flank's normal would overstate it). Runs on execution.threads, the same
/// figures whatever their count; polls execution.stop (throws core::Cancelled).
DeviationReport deviation(const HeightField& simulated, const surface::PartFaces& part,
                          const SimulationOptions& options, const std::vector<CellRegion>& regions = {},
                          const core::Execution& execution = {});

}  // namespace helicam::verify
