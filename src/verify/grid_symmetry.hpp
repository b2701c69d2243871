#pragma once
/// \file The rotational symmetry a simulation can use (private to the verify module). A grid centred on the part
/// axis with as many cells either side maps onto itself, cell onto cell, under rotations by 90°; when the stock on
/// it and a subset of the tool positions are invariant under the rotation by 360°/g (g = 2 or 4: a face of 2 or 4k
/// periods, a helix pass around it), the cut of that subset is computed on one g-th of the cells and copied round.

#include <cstddef>
#include <vector>

#include "helicam/verify/simulation.hpp"

namespace helicam::verify::detail {

/// Cells [ix0, ix1) x [iy0, iy1).
struct CellRect {
  int ix0 = 0, ix1 = 0, iy0 = 0, iy1 = 0;
};

/// Largest g in {4, 2} for which the field is centred (nx = ny odd, cell (n-1)/2 on the axis) and its stock
/// (the NaN mask and every height, to tolerance_mm) is the same after the rotation by 360°/g; 1 when none.
int rotation_order(const HeightField& f, double tolerance_mm);

/// Index of cell (ix, iy) after k rotations by 90° about the centre cell of an n x n grid.
inline std::size_t rotated_cell(int ix, int iy, int k, int n) {
  for (int i = 0; i < k; ++i) {
    const int t = ix;
    ix = n - 1 - iy;
    iy = t;
  }
  return static_cast<std::size_t>(iy) * static_cast<std::size_t>(n) + static_cast<std::size_t>(ix);
}

/// Largest g in {4, 2} for which the field is centred and its face (the NaN mask) is the same after the rotation by
/// 360°/g, whatever its heights; 1 when none.
int face_rotation_order(const HeightField& f);

/// Raises every cell to the highest of its rotations by multiples of 360°/g: the lowest field at or above f that the
/// rotation maps onto itself. The field must be centred with a face of that order (face_rotation_order).
void raise_to_symmetric(HeightField& f, int g);

/// The cells of one g-th of the grid (with the centre cell), as rectangles: their rotations by 360°/g cover every
/// cell of the n x n grid once.
std::vector<CellRect> fundamental_cells(int g, int n);

/// Reorders the positions so that the first ones are every position whose g - 1 rotations by 360°/g about the
/// part axis are positions of the set too (centre within tolerance_mm, axis within tolerance_mm per mm): a set that
/// is itself invariant under the rotation. Returns how many they are; the others follow.
std::size_t partition_periodic(std::vector<ToolPosition>& positions, int g, double tolerance_mm);

/// Copies the cut of the fundamental cells round: every cell of `cells` lower than a rotation of it by more than
/// tolerance_mm (the stock was invariant to that tolerance, so the cut lowered it) gives its height to that
/// rotation; a cell the cut left keeps its own height everywhere.
void copy_round(HeightField& f, int g, const std::vector<CellRect>& cells, double tolerance_mm);

}  // namespace helicam::verify::detail
