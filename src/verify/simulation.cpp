#include "helicam/verify/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <tuple>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "helicam/core/error.hpp"
#include "helicam/core/parallel.hpp"
#include "helicam/core/units.hpp"
#include "helicam/toolpath/toolpath.hpp"
#include "grid_symmetry.hpp"

namespace helicam::verify {

namespace {

constexpr int kTile = 16;  // cells per tile side; tiles carry the highest stock in them, to skip them fast
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Heights and positions that agree to this are the same for the rotational symmetry of the cut [mm]: 1 pm,
/// a thousandth of the 0.001 um the reports print.
constexpr double kSymmetryTolerance_mm = 1e-9;

void check(const SimulationOptions& o) {
  std::vector<core::Diagnostic> p;
  if (!(std::isfinite(o.cell_mm) && o.cell_mm > 0.0)) p.push_back(core::problem("cell_mm", o.cell_mm, "must be > 0 mm"));
  if (!(std::isfinite(o.stock_allowance_mm) && o.stock_allowance_mm > 0.0)) {
    p.push_back(core::problem("stock_allowance_mm", o.stock_allowance_mm, "must be > 0 mm"));
  }
  if (!p.empty()) throw core::InvalidInput(std::move(p));
}

/// A cylinder piece of the tool above the ball: axis from p0 along a for length L, radius rho.
struct Piece {
  Eigen::Vector3d p0;
  Eigen::Vector3d a;
  double length = 0.0;
  double rho = 0.0;
  double z_low = 0.0;  ///< no point of the piece is lower [mm]
  double reach2 = 0.0;  ///< rho^2 with a margin against rounding: see misses()
};

/// Whether the vertical line through (x, y) certainly misses the piece: every point of the piece lies within rho
/// of its axis, so its xy lies within rho of the axis' projection; a line farther from that segment (by a margin
/// far above rounding) meets no point of it, and lowest_on_piece would return +inf. Cheaper than that test.
bool misses(const Piece& c, double x, double y) {
  const double dx = c.length * c.a.x(), dy = c.length * c.a.y();
  const double wx = x - c.p0.x(), wy = y - c.p0.y();
  const double d2 = dx * dx + dy * dy;
  const double t = d2 > 0.0 ? std::clamp((wx * dx + wy * dy) / d2, 0.0, 1.0) : 0.0;
  const double ex = wx - t * dx, ey = wy - t * dy;
  return ex * ex + ey * ey > c.reach2;
}

/// Lowest z of the piece on the vertical line through (x, y), or +inf when the line misses it.
double lowest_on_piece(const Piece& c, double x, double y) {
  const Eigen::Vector3d w(x - c.p0.x(), y - c.p0.y(), 0.0);
  const double wa = w.dot(c.a);
  const double az = c.a.z();
  // Axial slab 0 <= wa + tau az <= L, with tau = z - p0.z (az > 0 for a tool pointing up).
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  if (std::abs(az) > 1e-12) {
    lo = std::min(-wa / az, (c.length - wa) / az);
    hi = std::max(-wa / az, (c.length - wa) / az);
  } else if (wa < 0.0 || wa > c.length) {
    return std::numeric_limits<double>::infinity();
  }
  // Radial: A tau^2 + B tau + C <= 0.
  const double A = 1.0 - az * az;
  const double B = -2.0 * az * wa;
  const double C = w.squaredNorm() - wa * wa - c.rho * c.rho;
  if (A < 1e-12) {
    if (C > 0.0) return std::numeric_limits<double>::infinity();
  } else {
    const double disc = B * B - 4.0 * A * C;
    if (disc < 0.0) return std::numeric_limits<double>::infinity();
    const double s = std::sqrt(disc);
    lo = std::max(lo, (-B - s) / (2.0 * A));
    hi = std::min(hi, (-B + s) / (2.0 * A));
  }
  return lo <= hi ? c.p0.z() + lo : std::numeric_limits<double>::infinity();
}

/// Lowest z any point of the piece can have above the rectangle [x0, x1] x [y0, y1], or +inf when no point of
/// it lies above the rectangle: a piece point is within rho of an axis point, so its xy lies within rho of the
/// axis' projection, and it is at most rho sin(tilt) below that axis point; the axis rises along the piece.
double lowest_over(const Piece& c, double x0, double x1, double y0, double y1) {
  const double ex0 = x0 - c.rho, ex1 = x1 + c.rho, ey0 = y0 - c.rho, ey1 = y1 + c.rho;
  const double dx = c.length * c.a.x();
  const double dy = c.length * c.a.y();
  double t0 = 0.0, t1 = 1.0;  // Liang-Barsky clip of the projected axis against the grown rectangle
  const auto clip = [&](double p, double q) {
    if (std::abs(p) < 1e-15) return q >= 0.0;
    const double r = q / p;
    if (p < 0.0) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
    return true;
  };
  if (!clip(-dx, c.p0.x() - ex0) || !clip(dx, ex1 - c.p0.x()) || !clip(-dy, c.p0.y() - ey0) ||
      !clip(dy, ey1 - c.p0.y()) || t0 > t1) {
    return std::numeric_limits<double>::infinity();
  }
  const double sideways = c.rho * std::sqrt(std::max(0.0, 1.0 - c.a.z() * c.a.z()));
  return c.p0.z() + t0 * c.length * c.a.z() - sideways;
}

}  // namespace

double motion_step_mm(double ball_radius_mm, double max_error_mm) { return std::sqrt(8.0 * ball_radius_mm * max_error_mm); }

namespace {

void check_face(const surface::PartFaces& part) {
  if (part.lower.profile || !part.upper.profile) {
    throw core::InvalidInput({core::problem("part", 0.0, "the simulation needs a part whose face is its upper bound "
                                                         "over a flat bottom (cam, gear, a tooth end setup)")});
  }
}

/// design_at for a part check_face accepted.
std::optional<CellDesign> design_of_face(const surface::PartFaces& part, const Eigen::Vector2d& c) {
  const double r = c.norm();
  if (r < part.r_inner_mm || r > part.r_outer_mm) return std::nullopt;
  double phi = std::atan2(c.y(), c.x());
  if (!part.full_turn) {
    if (phi < part.phi_begin_rad || phi > part.phi_end_rad) return std::nullopt;
  } else {
    phi = part.phi_begin_rad + std::fmod(phi - part.phi_begin_rad + 4.0 * core::two_pi, core::two_pi);
  }
  const drive::AngularProfile& profile = *part.upper.profile;
  const std::size_t seg = profile.segment_index(phi);
  const int copy = profile.period_rad > 0.0
                       ? static_cast<int>(std::floor((phi - profile.phi_begin_rad()) / profile.period_rad))
                       : 0;
  const double p = profile.segments[seg].pitch_mm_per_rad;
  return CellDesign{part.upper.z_at(phi), r / std::hypot(r, p),
                    copy * static_cast<int>(profile.segments.size()) + static_cast<int>(seg)};
}

}  // namespace

std::optional<CellDesign> design_at(const surface::PartFaces& part, const Eigen::Vector2d& xy_mm) {
  check_face(part);
  return design_of_face(part, xy_mm);
}

namespace {

/// The grid of make_stock with every cell NaN.
HeightField face_grid(const surface::PartFaces& part, const SimulationOptions& o) {
  check(o);
  check_face(part);
  HeightField f;
  f.cell_mm = o.cell_mm;
  // The whole face: a grid centred on the part axis with as many cells either side, which the rotations by 90°
  // map onto itself cell by cell (cut uses them).
  const double half = std::ceil((part.r_outer_mm + o.cell_mm) / o.cell_mm - 1e-9);
  const double extent = half * o.cell_mm;
  const Region box = o.region.value_or(Region{-extent, extent, -extent, extent});
  if (!(box.x_max_mm > box.x_min_mm && box.y_max_mm > box.y_min_mm)) {
    throw core::InvalidInput({core::problem("region", box.x_max_mm - box.x_min_mm, "must be a non-empty rectangle")});
  }
  const double nx = o.region ? std::ceil((box.x_max_mm - box.x_min_mm) / o.cell_mm) + 1.0 : 2.0 * half + 1.0;
  const double ny = o.region ? std::ceil((box.y_max_mm - box.y_min_mm) / o.cell_mm) + 1.0 : 2.0 * half + 1.0;
  if (!(nx * ny <= kMaxCells)) {
    throw core::InvalidInput({core::problem(
        "cell_mm", o.cell_mm,
        fmt::format("gives a grid of {} cells over the face; allowed: at most {}: coarsen the grid",
                    core::format_number(nx * ny), core::format_number(kMaxCells)))});
  }
  f.nx = static_cast<int>(nx);
  f.ny = static_cast<int>(ny);
  f.x0_mm = box.x_min_mm;
  f.y0_mm = box.y_min_mm;
  if (!o.region) f.axis_cell = static_cast<int>(half);
  f.z_mm.assign(static_cast<std::size_t>(f.nx) * f.ny, kNaN);
  return f;
}

/// Sets every cell of the part's face to height(cell centre, design there), on the threads.
template <class Height>
void fill_face(HeightField& f, const surface::PartFaces& part, const core::Execution& execution, Height&& height) {
  core::parallel_for(static_cast<std::size_t>(f.ny), execution, [&](std::size_t iy) {
    for (int ix = 0; ix < f.nx; ++ix) {
      const Eigen::Vector2d c = f.center_of(ix, static_cast<int>(iy));
      if (const std::optional<CellDesign> d = design_of_face(part, c)) {
        f.z_mm[iy * static_cast<std::size_t>(f.nx) + static_cast<std::size_t>(ix)] = height(c, *d);
      }
    }
  });
}

}  // namespace

HeightField make_stock(const surface::PartFaces& part, const SimulationOptions& o, const core::Execution& execution) {
  HeightField f = face_grid(part, o);
  fill_face(f, part, execution, [&](const Eigen::Vector2d&, const CellDesign& d) { return d.z_mm + o.stock_allowance_mm; });
  return f;
}

HeightField make_blank(const surface::PartFaces& part, const surface::Stock& stock, const SimulationOptions& o,
                       const core::Execution& execution) {
  if (std::vector<core::Diagnostic> problems = surface::check_stock(stock, part); !problems.empty()) {
    for (core::Diagnostic& d : problems) d.key = "stock." + d.key;
    throw core::InvalidInput(std::move(problems));
  }
  HeightField f = face_grid(part, o);
  fill_face(f, part, execution, [&](const Eigen::Vector2d& c, const CellDesign& d) {
    if (stock.kind == surface::StockKind::Annulus) return stock.z_max_mm;
    const std::optional<surface::StockColumn> column = surface::offset_column(part, stock.allowance_mm, c.x(), c.y());
    return column ? column->z_high_mm : d.z_mm + stock.allowance_mm;  // every face cell has one: the fallback is never taken
  });
  return f;
}

HeightField resample(const HeightField& model, const surface::PartFaces& part, const SimulationOptions& o,
                     const core::Execution& execution) {
  HeightField f = face_grid(part, o);
  if (model.nx <= 0 || model.ny <= 0 || !(model.cell_mm > 0.0)) {
    throw core::InvalidInput({core::problem("model", 0.0, "the material model to resample holds no cells")});
  }
  const auto height = [&](int ix, int iy) {
    if (ix < 0 || iy < 0 || ix >= model.nx || iy >= model.ny) return kNaN;
    return model.z_mm[static_cast<std::size_t>(iy) * model.nx + ix];
  };
  const double x0 = model.x_of(0), y0 = model.y_of(0);
  fill_face(f, part, execution, [&](const Eigen::Vector2d& c, const CellDesign&) {
    const double u = (c.x() - x0) / model.cell_mm, v = (c.y() - y0) / model.cell_mm;
    const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
    const double s = u - i, t = v - j;
    // The bilinear weights of the four cells around, over those of the face (all four but at the face's rim).
    double sum = 0.0, weight = 0.0;
    for (const auto& [a, b, w] : {std::tuple{i, j, (1 - s) * (1 - t)}, std::tuple{i + 1, j, s * (1 - t)},
                                  std::tuple{i, j + 1, (1 - s) * t}, std::tuple{i + 1, j + 1, s * t}}) {
      const double z = height(a, b);
      if (!std::isnan(z) && w > 0.0) {
        sum += w * z;
        weight += w;
      }
    }
    if (weight > 0.0) return sum / weight;
    // None: the highest of the model's face cells around (4 x 4 cells).
    double top = -std::numeric_limits<double>::infinity();
    for (int b = j - 1; b <= j + 2; ++b) {
      for (int a = i - 1; a <= i + 2; ++a) {
        const double z = height(a, b);
        if (!std::isnan(z)) top = std::max(top, z);
      }
    }
    return top;
  });
  for (const double z : f.z_mm) {
    if (z == -std::numeric_limits<double>::infinity()) {
      throw core::InvalidInput({core::problem("cell_mm", model.cell_mm, fmt::format(
          "the material model of {} mm cells does not cover the face on the grid of {} mm cells", model.cell_mm, o.cell_mm))});
    }
  }
  return f;
}

/// Tool positions one band cuts between two polls of the stop flag and two updates of the work counter: well under
/// a millisecond of work.
constexpr std::size_t kPositionsPerPoll = 256;

namespace {

/// What cut_cells saw of each position: the deepest material it removed (or, probing, would remove) at one cell [mm],
/// 0 in the air, and how far the cells it cut lie either side of its motion (across the step from the position
/// before it, in the face plane: the lowest and the highest offset; not measured when probing) [mm].
struct Engagement {
  std::vector<float> depth_mm;
  std::vector<float> across_min_mm, across_max_mm;
  void assign(std::size_t n) {
    depth_mm.assign(n, 0.0f);
    across_min_mm.assign(n, std::numeric_limits<float>::infinity());
    across_max_mm.assign(n, -std::numeric_limits<float>::infinity());
  }
};

/// Material removed from a cell by less than this does not count as the cell being cut for the width of cut [mm].
constexpr double kEngagedBy_mm = 1e-6;

/// Whether cut_cells cuts the stock or only measures how deep each position would cut into it as it stands.
enum class CutMode { Cut, Probe };

/// Cuts the cells of `cells` with the tool at every position, on threads that own bands of tile rows; counts the
/// positions in execution.work. With `engagement`, also what each position removed (merged over the bands). With
/// CutMode::Probe the stock is left as it is (the engagement is then what each position would remove from it).
void cut_cells(HeightField& f, const toolpath::Tool& tool, std::span<const ToolPosition> positions,
               const detail::CellRect& cells, const core::Execution& execution, Engagement* engagement = nullptr,
               CutMode mode = CutMode::Cut) {
  const bool probe = mode == CutMode::Probe;
  const double R = tool.radius_mm;
  const double corner = toolpath::corner_radius_of(tool);
  // The end's lowest point at squared horizontal distance e2 < R^2 from the axis, below the CL point: the sphere's
  // formula for a ball (any axis: a sphere), the flat bottom and the corner for a flat or bull end (axis +z).
  const bool ball = tool.shape == toolpath::ToolShape::Ball;
  const auto end_below = [&](double e2) {
    return ball ? std::sqrt(R * R - e2) : toolpath::end_depth_mm(tool, std::sqrt(e2));
  };
  const int tiles_x = (f.nx + kTile - 1) / kTile;
  const int tiles_y = (f.ny + kTile - 1) / kTile;
  const int cell_tx0 = cells.ix0 / kTile, cell_tx1 = (cells.ix1 - 1) / kTile;
  const int cell_ty0 = cells.iy0 / kTile, cell_ty1 = (cells.iy1 - 1) / kTile;
  std::vector<double> tile_max(static_cast<std::size_t>(tiles_x) * tiles_y, -std::numeric_limits<double>::infinity());
  for (int iy = cells.iy0; iy < cells.iy1; ++iy) {
    for (int ix = cells.ix0; ix < cells.ix1; ++ix) {
      const double z = f.z_mm[static_cast<std::size_t>(iy) * f.nx + ix];
      if (!std::isnan(z)) {
        double& m = tile_max[static_cast<std::size_t>(iy / kTile) * tiles_x + ix / kTile];
        m = std::max(m, z);
      }
    }
  }
  // Highest stock anywhere: a piece of the tool that stays above it cannot cut (the value only falls as the
  // stock is cut, so using the first one is conservative).
  double stock_top = -std::numeric_limits<double>::infinity();
  for (const double m : tile_max) stock_top = std::max(stock_top, m);
  if (stock_top == -std::numeric_limits<double>::infinity()) return;  // no stock among the cells
  // The tool's pieces above the end (flute, neck, shank, holder), each with its largest radius.
  std::vector<toolpath::ToolSection> sections;
  for (const toolpath::ToolSection& s : toolpath::envelope(tool)) {
    if (s.part != toolpath::ToolPart::End && s.z_end_mm > s.z_begin_mm) sections.push_back(s);
  }
  const auto cell_index = [&](int ix, int iy) { return static_cast<std::size_t>(iy) * f.nx + ix; };

  // Threads own bands of tile rows, so no two threads touch the same cell or tile.
  const int rows = cell_ty1 - cell_ty0 + 1;
  const int bands = std::max(1, std::min(core::resolve_threads(execution.threads), rows));
  execution.add_total(static_cast<std::uint64_t>(bands) * positions.size());
  std::vector<Engagement> per_band(engagement ? static_cast<std::size_t>(bands) : 0);
  for (Engagement& e : per_band) e.assign(positions.size());
  core::parallel_for(static_cast<std::size_t>(bands), bands, [&](std::size_t band) {
    Engagement* seen = engagement ? &per_band[band] : nullptr;
    const int ty0 = cell_ty0 + static_cast<int>(band) * rows / bands;
    const int ty1 = cell_ty0 + static_cast<int>(band + 1) * rows / bands;
    std::vector<Piece> pieces;
    std::vector<const Piece*> active;  // the pieces that can reach below the stock of the current tile
    std::size_t counted = 0;
    for (std::size_t index = 0; index < positions.size(); ++index) {
      const ToolPosition& pos = positions[index];
      double removed = 0.0;  // the deepest removal of this position in the band
      // The unit normal to the step from the position before, in the face plane (0: no sideways motion), and the
      // offsets along it of the cells this position cuts.
      Eigen::Vector2d across = Eigen::Vector2d::Zero();
      if (seen && !probe && index > 0) {
        const Eigen::Vector2d d = (pos.center_mm - positions[index - 1].center_mm).head<2>();
        if (d.norm() > 0.0) across = Eigen::Vector2d(-d.y(), d.x()).normalized();
      }
      double across_lo = std::numeric_limits<double>::infinity(), across_hi = -across_lo;
      const auto engaged = [&](double x, double y, double cut_mm) {
        if (!(cut_mm > kEngagedBy_mm)) return;
        const double offset = across.x() * (x - pos.center_mm.x()) + across.y() * (y - pos.center_mm.y());
        across_lo = std::min(across_lo, offset);
        across_hi = std::max(across_hi, offset);
      };
      if (++counted % kPositionsPerPoll == 0) {  // a few milliseconds of work
        execution.check_stop();
        execution.add_done(kPositionsPerPoll);
      }
      const Eigen::Vector3d a = pos.axis.normalized();
      const Eigen::Vector3d tip = pos.center_mm - corner * a;
      pieces.clear();
      double reach = R;  // xy radius of everything that can cut at this position
      for (const toolpath::ToolSection& s : sections) {
        Piece p;
        p.p0 = tip + s.z_begin_mm * a;
        p.a = a;
        p.length = s.z_end_mm - s.z_begin_mm;
        p.rho = std::max(s.r_begin_mm, s.r_end_mm);
        const double sideways = p.rho * std::sqrt(std::max(0.0, 1.0 - a.z() * a.z()));
        p.z_low = std::min(p.p0.z(), p.p0.z() + p.length * a.z()) - sideways;
        p.reach2 = p.rho * p.rho * (1.0 + 1e-9) + 1e-18;
        if (p.z_low >= stock_top) continue;  // above all the stock: it cannot cut
        pieces.push_back(p);
        reach = std::max(reach, std::hypot(p.p0.x() - pos.center_mm.x(), p.p0.y() - pos.center_mm.y()) + p.rho +
                                    p.length * std::sqrt(std::max(0.0, 1.0 - a.z() * a.z())));
      }
      const double cx = pos.center_mm.x();
      const double cy = pos.center_mm.y();
      const int tx_lo = std::max(cell_tx0, static_cast<int>(std::floor((cx - reach - f.x0_mm) / f.cell_mm)) / kTile);
      const int tx_hi = std::min(cell_tx1, static_cast<int>(std::floor((cx + reach - f.x0_mm) / f.cell_mm)) / kTile);
      const int ty_lo = std::max(ty0, static_cast<int>(std::floor((cy - reach - f.y0_mm) / f.cell_mm)) / kTile);
      const int ty_hi = std::min(ty1 - 1, static_cast<int>(std::floor((cy + reach - f.y0_mm) / f.cell_mm)) / kTile);
      for (int ty = ty_lo; ty <= ty_hi; ++ty) {
        for (int tx = tx_lo; tx <= tx_hi; ++tx) {
          double& tmax = tile_max[static_cast<std::size_t>(ty) * tiles_x + tx];
          // Lowest the tool can be over this tile: the ball's bottom over the tile's nearest point, the pieces' lows.
          const double x_lo = f.x0_mm + tx * kTile * f.cell_mm - 0.5 * f.cell_mm;
          const double y_lo = f.y0_mm + ty * kTile * f.cell_mm - 0.5 * f.cell_mm;
          const double dx = std::max({0.0, x_lo - cx, cx - (x_lo + kTile * f.cell_mm)});
          const double dy = std::max({0.0, y_lo - cy, cy - (y_lo + kTile * f.cell_mm)});
          const double d2 = dx * dx + dy * dy;
          double low = d2 < R * R ? pos.center_mm.z() - end_below(d2) : std::numeric_limits<double>::infinity();
          active.clear();
          for (const Piece& p : pieces) {
            const double over = lowest_over(p, x_lo, x_lo + kTile * f.cell_mm, y_lo, y_lo + kTile * f.cell_mm);
            if (over < tmax) active.push_back(&p);
            low = std::min(low, over);
          }
          if (!(low < tmax)) continue;
          double new_max = -std::numeric_limits<double>::infinity();
          const int ix0 = std::max(cells.ix0, tx * kTile), ix1 = std::min(cells.ix1, (tx + 1) * kTile);
          const int iy0 = std::max(cells.iy0, ty * kTile), iy1 = std::min(cells.iy1, (ty + 1) * kTile);
          if (active.empty()) {
            // Only the end reaches below this tile's stock: per row, the cells of its disc (the index range widened
            // by a cell against rounding; the same exact test and height as below decide), then the tile's new top.
            const double R2 = R * R;
            for (int iy = iy0; iy < iy1; ++iy) {
              const double y = f.y_of(iy);
              const double dy2 = (y - cy) * (y - cy);
              if (!(dy2 < R2)) continue;
              const double half = std::sqrt(R2 - dy2);
              const int first = std::max(ix0, static_cast<int>(std::floor((cx - half - f.x_of(0)) / f.cell_mm)) - 1);
              const int last = std::min(ix1 - 1, static_cast<int>(std::ceil((cx + half - f.x_of(0)) / f.cell_mm)) + 1);
              double* row = f.z_mm.data() + cell_index(0, iy);
              for (int ix = first; ix <= last; ++ix) {
                const double x = f.x_of(ix);
                const double e2 = (x - cx) * (x - cx) + dy2;
                if (e2 < R2) {
                  const double bottom = pos.center_mm.z() - end_below(e2);
                  if (bottom < row[ix]) {  // false for NaN: cells outside the face
                    removed = std::max(removed, row[ix] - bottom);
                    if (seen && !probe) engaged(x, f.y_of(iy), row[ix] - bottom);
                    if (!probe) row[ix] = bottom;
                  }
                }
              }
            }
            if (probe) continue;
            for (int iy = iy0; iy < iy1; ++iy) {
              const double* row = f.z_mm.data() + cell_index(0, iy);
              for (int ix = ix0; ix < ix1; ++ix) {
                if (row[ix] > new_max) new_max = row[ix];  // false for NaN: cells outside the face do not count
              }
            }
            tmax = new_max;
            continue;
          }
          for (int iy = iy0; iy < iy1; ++iy) {
            for (int ix = ix0; ix < ix1; ++ix) {
              double& cell = f.z_mm[cell_index(ix, iy)];
              if (std::isnan(cell)) continue;
              const double before = cell;
              double z = cell;
              const double x = f.x_of(ix);
              const double y = f.y_of(iy);
              const double e2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
              if (e2 < R * R) z = std::min(z, pos.center_mm.z() - end_below(e2));
              for (const Piece* p : active) {
                if (p->z_low < z && !misses(*p, x, y)) z = std::min(z, lowest_on_piece(*p, x, y));
              }
              removed = std::max(removed, before - z);
              if (seen && !probe) engaged(x, y, before - z);
              if (!probe) cell = z;
              new_max = std::max(new_max, z);
            }
          }
          if (!probe) tmax = new_max;
        }
      }
      if (seen) {
        seen->depth_mm[index] = static_cast<float>(removed);
        seen->across_min_mm[index] = static_cast<float>(across_lo);
        seen->across_max_mm[index] = static_cast<float>(across_hi);
      }
    }
  }, 1);  // one band per chunk: with the default chunk every band would run on one thread
  if (engagement) {
    engagement->assign(positions.size());
    for (const Engagement& e : per_band) {
      for (std::size_t i = 0; i < positions.size(); ++i) {
        engagement->depth_mm[i] = std::max(engagement->depth_mm[i], e.depth_mm[i]);
        engagement->across_min_mm[i] = std::min(engagement->across_min_mm[i], e.across_min_mm[i]);
        engagement->across_max_mm[i] = std::max(engagement->across_max_mm[i], e.across_max_mm[i]);
      }
    }
  }
}

/// A step that descends within this angle of the tool axis is a straight plunge [rad]: 5°.
constexpr double kPlungeCone_rad = 5.0 * core::pi / 180.0;

/// The engagement figures of positions cut in order: which cut, the deepest cut at one spot (axial), the widest
/// (radial: the width across its step of the cells a sideways step cut, a cell's width added for the cells' own
/// extent), the deepest straight plunge (a run of cutting steps that descend within kPlungeCone_rad of the axis, the
/// descent summed), and the steepest descent of a cutting step.
void add_engagement(CutStats& stats, std::span<const ToolPosition> positions, const Engagement& seen, double cell_mm) {
  double plunge = 0.0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double depth = seen.depth_mm[i];
    if (depth > 0.0) ++stats.cutting_positions;
    stats.max_axial_engagement_mm = std::max(stats.max_axial_engagement_mm, depth);
    if (i == 0) continue;
    const Eigen::Vector3d step = positions[i].center_mm - positions[i - 1].center_mm;
    const double sideways = std::hypot(step.x(), step.y());
    const bool steep = -step.z() > sideways;
    const bool straight_down = -step.z() > 0.0 && sideways <= -step.z() * std::tan(kPlungeCone_rad);
    plunge = straight_down && depth > 0.0 ? plunge - step.z() : 0.0;
    stats.max_plunge_mm = std::max(stats.max_plunge_mm, plunge);
    if (depth > 0.0 && -step.z() > 0.0) {
      stats.steepest_descent_rad = std::max(stats.steepest_descent_rad, std::atan2(-step.z(), sideways));
    }
    if (!steep && sideways > 0.0 && seen.across_max_mm[i] >= seen.across_min_mm[i]) {
      stats.max_radial_engagement_mm = std::max(
          stats.max_radial_engagement_mm,
          static_cast<double>(seen.across_max_mm[i]) - static_cast<double>(seen.across_min_mm[i]) + cell_mm);
    }
  }
}

}  // namespace

namespace {

/// Refuses a tool that is not valid, and a flat or bull end at a position whose axis is not the part axis.
void check_cutter(const toolpath::Tool& tool, std::span<const ToolPosition> positions) {
  if (std::vector<core::Diagnostic> problems = toolpath::validate(tool); !problems.empty()) {
    for (core::Diagnostic& d : problems) d.key = "tool." + d.key;
    throw core::InvalidInput(std::move(problems));
  }
  if (tool.shape != toolpath::ToolShape::Ball) {
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const Eigen::Vector3d a = positions[i].axis.normalized();
      if (!toolpath::along_part_axis(a)) {
        throw core::InvalidInput({core::problem(
            "tool.shape", static_cast<double>(i),
            fmt::format("a {} end is simulated with its axis along the part axis (+z); position {} has the axis ({}, {}, "
                        "{}): use a ball end mill for tilted tool axes",
                        toolpath::shape_name(tool.shape), i, a.x(), a.y(), a.z()))});
      }
    }
  }
}

}  // namespace

std::vector<float> penetration(const HeightField& stock, const toolpath::Tool& tool,
                               std::span<const ToolPosition> positions, const core::Execution& execution) {
  check_cutter(tool, positions);
  Engagement seen;
  seen.assign(positions.size());
  if (stock.nx <= 0 || stock.ny <= 0 || positions.empty()) return seen.depth_mm;
  // Probing writes nothing: the stock is read only.
  cut_cells(const_cast<HeightField&>(stock), tool, positions, {0, stock.nx, 0, stock.ny}, execution, &seen,
            CutMode::Probe);
  return seen.depth_mm;
}

CutStats cut(HeightField& f, const toolpath::Tool& tool, std::vector<ToolPosition> positions,
             const SimulationOptions& o, const core::Execution& execution) {
  check(o);
  check_cutter(tool, positions);
  CutStats stats;
  stats.other_positions = positions.size();
  if (f.nx <= 0 || f.ny <= 0) return stats;
  const detail::CellRect all{0, f.nx, 0, f.ny};
  if (o.measure_engagement) {
    Engagement seen;
    cut_cells(f, tool, positions, all, execution, &seen);
    add_engagement(stats, positions, seen, f.cell_mm);
    return stats;
  }
  int g = o.use_symmetry ? detail::rotation_order(f, kSymmetryTolerance_mm) : 1;
  // A stock that is not symmetric (a model earlier operations cut) on a face that is: the periodic positions cut the
  // lowest symmetric field above it instead, and the stock is then the lower of the two at every cell. The result
  // is the same: a cut takes the minimum of the stock and the tool's lowest point over each cell.
  std::vector<double> unsymmetric;
  std::size_t periodic = 0;
  if (o.use_symmetry && g == 1) {
    const int face = detail::face_rotation_order(f);
    for (const int order : {4, 2}) {
      if (order > face) continue;
      periodic = detail::partition_periodic(positions, order, kSymmetryTolerance_mm);
      if (2 * periodic > positions.size()) {  // worth it: most positions repeat
        g = order;
        break;
      }
    }
    if (g > 1) {
      unsymmetric = f.z_mm;
      detail::raise_to_symmetric(f, g);
    }
  } else if (g > 1) {
    periodic = detail::partition_periodic(positions, g, kSymmetryTolerance_mm);
  }
  if (g == 1) {
    cut_cells(f, tool, positions, all, execution);
    return stats;
  }
  // The positions the rotation by 360/g maps onto positions of the set form an invariant set: its cut of a cell is
  // its cut of the cell's rotations (the stock is invariant too), so it is computed on one g-th of the cells and
  // copied round. The other positions (links, entries, anything not periodic) then cut every cell.
  const std::span<const ToolPosition> repeating(positions.data(), periodic);
  const std::span<const ToolPosition> rest(positions.data() + periodic, positions.size() - periodic);
  const std::vector<detail::CellRect> fundamental = detail::fundamental_cells(g, f.nx);
  for (const detail::CellRect& r : fundamental) cut_cells(f, tool, repeating, r, execution);
  detail::copy_round(f, g, fundamental, kSymmetryTolerance_mm);
  for (std::size_t i = 0; i < unsymmetric.size(); ++i) f.z_mm[i] = std::min(f.z_mm[i], unsymmetric[i]);  // NaN stays
  if (!rest.empty()) cut_cells(f, tool, rest, all, execution);
  stats.symmetry_order = g;
  stats.periodic_positions = repeating.size();
  stats.other_positions = rest.size();
  return stats;
}

namespace {

/// What deviation measures on one row of cells; rows are merged in row order.
struct RowDeviation {
  double deepest = 0.0;  ///< deepest gouge [mm]
  std::size_t deepest_cell = 0;
  double scallop_sum = 0.0;
  double max_scallop = 0.0;
  double max_outside = 0.0;
  std::size_t max_outside_cell = 0;
  bool outside_capped = false;
  std::size_t cells = 0, band_cells = 0, uncut_band_cells = 0;
};

}  // namespace

DeviationReport deviation(const HeightField& f, const surface::PartFaces& part, const SimulationOptions& o,
                          const std::vector<CellRegion>& regions, const core::Execution& execution) {
  check_face(part);
  if (!regions.empty() && regions.size() != f.z_mm.size()) {
    throw core::InvalidInput({core::problem("regions", static_cast<double>(regions.size()),
                                            fmt::format("must hold one region per cell ({})", f.z_mm.size()))});
  }
  DeviationReport r;
  r.deviation_mm.assign(f.z_mm.size(), std::numeric_limits<float>::quiet_NaN());
  std::vector<RowDeviation> rows(static_cast<std::size_t>(std::max(f.ny, 0)));
  const int n = static_cast<int>(part.flanks.size());
  core::parallel_for(rows.size(), execution, [&](std::size_t iy) {
    RowDeviation& row = rows[iy];
    for (int ix = 0; ix < f.nx; ++ix) {
      const std::size_t i = iy * static_cast<std::size_t>(f.nx) + static_cast<std::size_t>(ix);
      if (std::isnan(f.z_mm[i])) continue;
      const CellRegion region = regions.empty() ? CellRegion::Band : regions[i];
      if (region == CellRegion::Ignored) continue;
      const Eigen::Vector2d c = f.center_of(ix, static_cast<int>(iy));
      const std::optional<CellDesign> design = design_of_face(part, c);
      if (!design) continue;  // a stock cell outside this part's face: not the part the stock was made of
      double d = (f.z_mm[i] - design->z_mm) * design->normal_z;
      if (d < 0.0) {
        // Inside the material: the exact distance to the nearest face around the cell.
        const Eigen::Vector3d p(c.x(), c.y(), f.z_mm[i]);
        double nearest = -d;
        for (const int k : {design->flank - 1, design->flank, design->flank + 1}) {
          const int kk = part.full_turn ? (k + n) % n : k;
          if (kk < 0 || kk >= n) continue;
          nearest = std::min(nearest, part.flanks[static_cast<std::size_t>(kk)].surface.closest_point(p).distance_mm);
        }
        d = -nearest;
      }
      r.deviation_mm[i] = static_cast<float>(d);
      ++row.cells;
      const bool uncut = f.z_mm[i] >= design->z_mm + o.stock_allowance_mm;
      if (-d > row.deepest) {
        row.deepest = -d;
        row.deepest_cell = i;
      }
      if (region == CellRegion::Band) {
        ++row.band_cells;
        row.max_scallop = std::max(row.max_scallop, d);
        row.scallop_sum += std::max(d, 0.0);
        if (uncut) ++row.uncut_band_cells;
      } else {
        if (d > row.max_outside) {
          row.max_outside = d;
          row.max_outside_cell = i;
        }
        row.outside_capped = row.outside_capped || uncut;
      }
    }
  }, 8);
  double sum = 0.0;
  for (const RowDeviation& row : rows) {  // in row order: the first deepest cell wins, as in a scan of the grid
    if (row.deepest > r.max_gouge_mm) {
      r.max_gouge_mm = row.deepest;
      r.worst_gouge_xy = f.center_of(static_cast<int>(row.deepest_cell % f.nx), static_cast<int>(row.deepest_cell / f.nx));
    }
    sum += row.scallop_sum;
    r.max_scallop_mm = std::max(r.max_scallop_mm, row.max_scallop);
    if (row.max_outside > r.max_outside_band_mm) {
      r.max_outside_band_mm = row.max_outside;
      r.max_outside_band_xy =
          f.center_of(static_cast<int>(row.max_outside_cell % f.nx), static_cast<int>(row.max_outside_cell / f.nx));
    }
    r.outside_band_capped = r.outside_band_capped || row.outside_capped;
    r.cells += row.cells;
    r.band_cells += row.band_cells;
    r.uncut_band_cells += row.uncut_band_cells;
  }
  r.mean_scallop_mm = r.band_cells ? sum / static_cast<double>(r.band_cells) : 0.0;
  r.uncut_band_area_mm2 = static_cast<double>(r.uncut_band_cells) * f.cell_mm * f.cell_mm;
  return r;
}

namespace {

/// What deviation_from_target measures on one row.
/// A lower bound of the distance from any point above or below xy to the flank: the distance, in the face plane, from
/// xy to the angular sector the flank spans (rho sin of the angle between them, up to a right angle) [mm].
double sideways_distance_mm(const surface::HelicoidFlank& flank, const Eigen::Vector2d& xy) {
  const surface::FlankDomain& d = flank.domain;
  const double half = 0.5 * (d.phi_max_rad - d.phi_min_rad);
  if (!(half < core::pi)) return 0.0;  // a whole turn or more
  const double off = std::remainder(std::atan2(xy.y(), xy.x()) - 0.5 * (d.phi_min_rad + d.phi_max_rad), core::two_pi);
  const double gap = std::abs(off) - half;
  if (gap <= 0.0) return 0.0;
  return xy.norm() * std::sin(std::min(gap, 0.5 * core::pi));
}

/// A cell lower than its height before an operation by more than this was cut by it [mm]: far above the rounding of
/// a height to float (0.5 um at 10 m), far below any gouge tolerance.
constexpr double kLoweredBy_mm = 1e-6;

struct RowTarget {
  double min = std::numeric_limits<double>::infinity(), max = -std::numeric_limits<double>::infinity();
  std::size_t min_cell = 0, max_cell = 0, cells = 0;
  double sum = 0.0;
};

}  // namespace

TargetDeviation deviation_from_target(const HeightField& f, const surface::PartFaces& part, double offset_mm,
                                      const std::vector<float>* cut_from, const core::Execution& execution) {
  check_face(part);
  if (cut_from && cut_from->size() != f.z_mm.size()) {
    throw core::InvalidInput({core::problem("cut_from", static_cast<double>(cut_from->size()),
                                            fmt::format("must hold one height per cell ({})", f.z_mm.size()))});
  }
  TargetDeviation r;
  r.deviation_mm.assign(f.z_mm.size(), std::numeric_limits<float>::quiet_NaN());
  std::vector<RowTarget> rows(static_cast<std::size_t>(std::max(f.ny, 0)));
  const int n = static_cast<int>(part.flanks.size());
  core::parallel_for(rows.size(), execution, [&](std::size_t iy) {
    RowTarget& row = rows[iy];
    for (int ix = 0; ix < f.nx; ++ix) {
      const std::size_t i = iy * static_cast<std::size_t>(f.nx) + static_cast<std::size_t>(ix);
      if (std::isnan(f.z_mm[i])) continue;
      const Eigen::Vector2d c = f.center_of(ix, static_cast<int>(iy));
      const std::optional<CellDesign> design = design_of_face(part, c);
      if (!design) continue;
      const Eigen::Vector3d p(c.x(), c.y(), f.z_mm[i]);
      // The flank under the cell first, then its neighbours out to two either side, each unless it is farther than
      // the nearest so far whatever its height (exact: a flank that cannot be nearer is not needed).
      double nearest = part.flanks[static_cast<std::size_t>(design->flank)].surface.closest_point(p).distance_mm;
      for (const int k : {design->flank - 1, design->flank + 1, design->flank - 2, design->flank + 2}) {
        const int kk = part.full_turn ? (k + n) % n : k;
        if (kk < 0 || kk >= n || kk == design->flank) continue;
        const surface::HelicoidFlank& flank = part.flanks[static_cast<std::size_t>(kk)].surface;
        if (sideways_distance_mm(flank, c) >= nearest) continue;
        nearest = std::min(nearest, flank.closest_point(p).distance_mm);
      }
      const double d = (f.z_mm[i] < design->z_mm ? -nearest : nearest) - offset_mm;
      r.deviation_mm[i] = static_cast<float>(d);
      ++row.cells;
      row.sum += d;
      const bool lowered = !cut_from || f.z_mm[i] < static_cast<double>((*cut_from)[i]) - kLoweredBy_mm;
      if (lowered && d < row.min) {
        row.min = d;
        row.min_cell = i;
      }
      if (d > row.max) {
        row.max = d;
        row.max_cell = i;
      }
    }
  }, 8);
  double sum = 0.0;
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const RowTarget& row : rows) {  // in row order: the first extreme cell wins
    if (row.cells == 0) continue;
    const auto xy = [&](std::size_t cell) {
      return f.center_of(static_cast<int>(cell % f.nx), static_cast<int>(cell / f.nx));
    };
    if (row.min < low) {
      low = row.min;
      r.min_xy = xy(row.min_cell);
    }
    if (row.max > high) {
      high = row.max;
      r.max_xy = xy(row.max_cell);
    }
    sum += row.sum;
    r.cells += row.cells;
  }
  if (r.cells > 0) {
    r.min_mm = std::isfinite(low) ? low : 0.0;  // no cell lowered: nothing cut below the target
    r.max_mm = high;
    r.mean_mm = sum / static_cast<double>(r.cells);
  }
  return r;
}

}  // namespace helicam::verify
