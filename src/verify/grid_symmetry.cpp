#include "grid_symmetry.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "helicam/core/parallel.hpp"

namespace helicam::verify::detail {

namespace {

/// The rotation by k x 90° about the z axis: exact in floating point (a swap and a negation).
Eigen::Vector3d quarter_turns(const Eigen::Vector3d& v, int k) {
  Eigen::Vector3d r = v;
  for (int i = 0; i < k; ++i) r = Eigen::Vector3d(-r.y(), r.x(), r.z());
  return r;
}

/// Heights equal to tolerance, NaN equal to NaN.
bool same_height(double a, double b, double tolerance_mm) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= tolerance_mm;
}

/// Whether the field (its NaN mask, and with `heights` every height to tolerance) is the same after the rotation.
bool invariant(const HeightField& f, int quarter_turns_per_step, double tolerance_mm, bool heights = true) {
  const int n = f.nx;
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(n) + static_cast<std::size_t>(ix);
      const double other = f.z_mm[rotated_cell(ix, iy, quarter_turns_per_step, n)];
      if (heights ? !same_height(f.z_mm[i], other, tolerance_mm) : std::isnan(f.z_mm[i]) != std::isnan(other)) return false;
    }
  }
  return true;
}

/// Bucket size of the position lookup [mm]: far above the match tolerance, far below the spacing of positions.
constexpr double kBucket_mm = 1e-3;
constexpr std::int64_t kKeyRange = std::int64_t{1} << 20;  // buckets either side of the axis per coordinate

/// Open-addressing table of position indices, hashed by the bucket of the centre.
class PositionLookup {
 public:
  explicit PositionLookup(const std::vector<ToolPosition>& positions) : positions_(positions) {
    // At most two thirds full (linear probing stays short), 4 bytes a slot: 35 MB for the D2 gear's 4.3 million.
    const std::size_t capacity = std::bit_ceil(positions.size() + positions.size() / 2 + 2);
    slots_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
    for (std::uint32_t i = 0; i < positions.size(); ++i) {
      std::uint64_t key = 0;
      if (!bucket_key(positions[i].center_mm, key)) continue;  // too far out to be looked up: never matched
      std::size_t s = hash(key);
      while (slots_[s] != kEmpty) s = (s + 1) & mask_;
      slots_[s] = i;
    }
  }

  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  /// Whether position i is in the table (find can return it) and lies within tolerance of (center, axis).
  bool matches(std::size_t i, const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double tolerance_mm) const {
    std::uint64_t key = 0;
    return bucket_key(positions_[i].center_mm, key) && positions_[i].axis.allFinite() &&
           near(positions_[i], center, axis, tolerance_mm);
  }

  /// A position within tolerance of (center, axis), or kNone when there is none.
  std::size_t find(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double tolerance_mm) const {
    // Every bucket the tolerance box around the centre touches (one, unless the centre is next to a bucket edge).
    std::int64_t lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
      lo[c] = static_cast<std::int64_t>(std::floor((center[c] - tolerance_mm) / kBucket_mm));
      hi[c] = static_cast<std::int64_t>(std::floor((center[c] + tolerance_mm) / kBucket_mm));
    }
    for (std::int64_t bx = lo[0]; bx <= hi[0]; ++bx) {
      for (std::int64_t by = lo[1]; by <= hi[1]; ++by) {
        for (std::int64_t bz = lo[2]; bz <= hi[2]; ++bz) {
          std::uint64_t key = 0;
          if (!make_key(bx, by, bz, key)) return kNone;
          for (std::size_t s = hash(key); slots_[s] != kEmpty; s = (s + 1) & mask_) {
            const ToolPosition& p = positions_[slots_[s]];
            if (p.axis.allFinite() && near(p, center, axis, tolerance_mm)) return slots_[s];
          }
        }
      }
    }
    return kNone;
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xffffffffu;

  /// Within tolerance of (center, axis) in every coordinate.
  static bool near(const ToolPosition& p, const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                   double tolerance_mm) {
    return (p.center_mm - center).cwiseAbs().maxCoeff() <= tolerance_mm &&
           (p.axis - axis).cwiseAbs().maxCoeff() <= tolerance_mm;
  }
  static bool make_key(std::int64_t bx, std::int64_t by, std::int64_t bz, std::uint64_t& key) {
    if (std::abs(bx) >= kKeyRange || std::abs(by) >= kKeyRange || std::abs(bz) >= kKeyRange) return false;
    key = (static_cast<std::uint64_t>(bx + kKeyRange) << 42) | (static_cast<std::uint64_t>(by + kKeyRange) << 21) |
          static_cast<std::uint64_t>(bz + kKeyRange);
    return true;
  }
  static bool bucket_key(const Eigen::Vector3d& c, std::uint64_t& key) {
    if (!c.allFinite()) return false;
    return make_key(static_cast<std::int64_t>(std::floor(c.x() / kBucket_mm)),
                    static_cast<std::int64_t>(std::floor(c.y() / kBucket_mm)),
                    static_cast<std::int64_t>(std::floor(c.z() / kBucket_mm)), key);
  }
  std::size_t hash(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ull) >> 17) & mask_;
  }

  const std::vector<ToolPosition>& positions_;
  std::vector<std::uint32_t> slots_;
  std::size_t mask_ = 0;
};

}  // namespace

int rotation_order(const HeightField& f, double tolerance_mm) {
  if (f.axis_cell < 1 || f.nx != 2 * f.axis_cell + 1 || f.ny != f.nx) return 1;
  if (invariant(f, 1, tolerance_mm)) return 4;
  if (invariant(f, 2, tolerance_mm)) return 2;
  return 1;
}

int face_rotation_order(const HeightField& f) {
  if (f.axis_cell < 1 || f.nx != 2 * f.axis_cell + 1 || f.ny != f.nx) return 1;
  if (invariant(f, 1, 0.0, false)) return 4;
  if (invariant(f, 2, 0.0, false)) return 2;
  return 1;
}

void raise_to_symmetric(HeightField& f, int g) {
  const int n = f.nx;
  const int step = 4 / g;
  for (const CellRect& r : fundamental_cells(g, n)) {
    for (int iy = r.iy0; iy < r.iy1; ++iy) {
      for (int ix = r.ix0; ix < r.ix1; ++ix) {
        double top = f.z_mm[rotated_cell(ix, iy, 0, n)];
        if (std::isnan(top)) continue;
        for (int k = 1; k < g; ++k) top = std::max(top, f.z_mm[rotated_cell(ix, iy, k * step, n)]);
        for (int k = 0; k < g; ++k) f.z_mm[rotated_cell(ix, iy, k * step, n)] = top;
      }
    }
  }
}

std::vector<CellRect> fundamental_cells(int g, int n) {
  const int h = (n - 1) / 2;
  if (g == 4) return {{h + 1, n, h, n}, {h, h + 1, h, h + 1}};  // a > 0, b >= 0; the centre
  if (g == 2) return {{0, n, h + 1, n}, {h, n, h, h + 1}};      // b > 0; b = 0, a >= 0
  return {{0, n, 0, n}};
}

std::size_t partition_periodic(std::vector<ToolPosition>& positions, int g, double tolerance_mm) {
  if (g <= 1 || positions.size() >= 0xffffffffu) return 0;
  std::vector<std::uint8_t> periodic(positions.size(), 0);
  {
    const PositionLookup lookup(positions);
    const int step = 4 / g;  // quarter turns per rotation by 360°/g
    // Runs of positions, each in order: the image of the next position is most often the position after the image
    // of this one (a pass repeats in every period), so that one is tried before the table. Either way the answer is
    // whether some position lies within tolerance of the image: the same whatever the runs.
    constexpr std::size_t kRun = 4096;
    core::parallel_for((positions.size() + kRun - 1) / kRun, 0, [&](std::size_t run) {
      std::size_t hint[3] = {PositionLookup::kNone, PositionLookup::kNone, PositionLookup::kNone};
      for (std::size_t i = run * kRun; i < std::min(positions.size(), (run + 1) * kRun); ++i) {
        bool all = true;
        for (int k = 1; k < g && all; ++k) {
          const Eigen::Vector3d c = quarter_turns(positions[i].center_mm, k * step);
          const Eigen::Vector3d a = quarter_turns(positions[i].axis, k * step);
          std::size_t& h = hint[k - 1];
          if (h != PositionLookup::kNone && h + 1 < positions.size() && lookup.matches(h + 1, c, a, tolerance_mm)) {
            ++h;
          } else {
            h = lookup.find(c, a, tolerance_mm);
            all = h != PositionLookup::kNone;
          }
        }
        periodic[i] = all ? 1 : 0;
      }
    }, 1);
  }
  // In place, both ends toward the middle: deterministic, and no second copy of the positions.
  std::size_t lo = 0, hi = positions.size();
  for (;;) {
    while (lo < hi && periodic[lo]) ++lo;
    while (lo < hi && !periodic[hi - 1]) --hi;
    if (lo >= hi) break;
    std::swap(positions[lo], positions[hi - 1]);
    std::swap(periodic[lo], periodic[hi - 1]);
  }
  return lo;
}

void copy_round(HeightField& f, int g, const std::vector<CellRect>& cells, double tolerance_mm) {
  const int n = f.nx;
  const int h = (n - 1) / 2;
  const int step = 4 / g;
  for (const CellRect& r : cells) {
    for (int iy = r.iy0; iy < r.iy1; ++iy) {
      for (int ix = r.ix0; ix < r.ix1; ++ix) {
        if (ix == h && iy == h) continue;  // the centre is its own rotation
        const double z = f.z_mm[static_cast<std::size_t>(iy) * static_cast<std::size_t>(n) + static_cast<std::size_t>(ix)];
        if (std::isnan(z)) continue;
        for (int k = 1; k < g; ++k) {
          double& other = f.z_mm[rotated_cell(ix, iy, k * step, n)];
          if (z < other - tolerance_mm) other = z;  // the cut lowered the cell; an uncut one keeps its own height
        }
      }
    }
  }
}

}  // namespace helicam::verify::detail
