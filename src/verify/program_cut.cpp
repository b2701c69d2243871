#include "helicam/verify/program_cut.hpp"

#include <algorithm>
#include <optional>
#include <utility>

namespace helicam::verify {

namespace {

/// Adds the figures of a stretch's cut to the program's.
void add(CutStats& total, const CutStats& part) {
  total.symmetry_order = std::max(total.symmetry_order, part.symmetry_order);
  total.periodic_positions += part.periodic_positions;
  total.other_positions += part.other_positions;
  total.cutting_positions += part.cutting_positions;
  total.max_axial_engagement_mm = std::max(total.max_axial_engagement_mm, part.max_axial_engagement_mm);
  total.max_radial_engagement_mm = std::max(total.max_radial_engagement_mm, part.max_radial_engagement_mm);
  total.max_plunge_mm = std::max(total.max_plunge_mm, part.max_plunge_mm);
  total.steepest_descent_rad = std::max(total.steepest_descent_rad, part.steepest_descent_rad);
}

/// The deepest penetration of one rapid, or nothing when it stays within `allowed_mm`.
std::optional<RapidHit> hit_of(const std::vector<float>& depth, const RapidMotion& rapid, double allowed_mm) {
  const auto deepest = std::max_element(depth.begin(), depth.end());
  if (deepest == depth.end() || !(*deepest > allowed_mm)) return std::nullopt;
  const auto k = static_cast<std::size_t>(deepest - depth.begin());
  return RapidHit{rapid.block, rapid.positions[k].center_mm, *deepest};
}

}  // namespace

ProgramCut cut_program(HeightField& stock, const toolpath::Tool& tool, ProgramMotion motion,
                       const SimulationOptions& options, double rapid_depth_mm, const core::Execution& execution) {
  ProgramCut result;
  // Against the material before the program: a rapid clear of it is clear at its own time.
  std::vector<const RapidMotion*> suspect;
  for (const RapidMotion& rapid : motion.rapids) {
    if (hit_of(penetration(stock, tool, rapid.positions, execution), rapid, rapid_depth_mm)) suspect.push_back(&rapid);
  }
  result.rapids_checked_in_order = suspect.size();
  if (suspect.empty()) {
    result.stats = cut(stock, tool, std::move(motion.positions), options, execution);
    return result;
  }
  result.stats.other_positions = 0;
  std::size_t done = 0;  // feed positions cut so far
  for (const RapidMotion* rapid : suspect) {
    if (rapid->after > done) {
      add(result.stats, cut(stock, tool, {motion.positions.begin() + static_cast<std::ptrdiff_t>(done),
                                          motion.positions.begin() + static_cast<std::ptrdiff_t>(rapid->after)},
                            options, execution));
      done = rapid->after;
    }
    if (auto hit = hit_of(penetration(stock, tool, rapid->positions, execution), *rapid, rapid_depth_mm)) {
      result.rapid_hits.push_back(*hit);
    }
  }
  if (done < motion.positions.size()) {
    add(result.stats, cut(stock, tool, {motion.positions.begin() + static_cast<std::ptrdiff_t>(done), motion.positions.end()},
                          options, execution));
  }
  return result;
}

}  // namespace helicam::verify
