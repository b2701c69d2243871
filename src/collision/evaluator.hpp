#pragma once
// The per-position check shared by check_toolpath, the responses and the clearance callback.

#include <optional>
#include <vector>

#include "helicam/collision/check_toolpath.hpp"
#include "helicam/collision/gouge_checker.hpp"
#include "helicam/collision/tool_body.hpp"
#include "helicam/toolpath/drop_cutter.hpp"

namespace helicam::collision::detail {

class Evaluator {
 public:
  /// Validates options and tool; throws core::InvalidInput naming the key. A flat or bull end is checked with its
  /// axis along the part axis only (check_vertical).
  Evaluator(const GougeChecker& checker, const toolpath::Tool& tool, const CheckOptions& options);

  /// Every event and body clearance at one tool position.
  PositionCheck evaluate(const toolpath::Pose& pose) const;
  /// Early-exit version: true when the position has no event at all.
  bool clear(const toolpath::Pose& pose) const;
  /// min (distance - radius) of the non-cutting bodies to the part and of every body to the obstacles [mm],
  /// capped at clearance + report range.
  double body_clearance(const toolpath::Pose& pose) const;

  /// Distance from the CL point to the farthest station of the tool [mm].
  double lever_mm() const { return lever_; }
  /// How far from the axis the points lie whose motion bounds the end's sampling: 0 for a ball (its centre's
  /// distance is what the bound is about), the tool radius for a flat or bull end (every point of it) [mm].
  double end_reach_mm() const { return ball_ ? 0.0 : radius_; }
  const CheckOptions& options() const { return options_; }
  /// The tool as checked: grown by options().stock_to_leave_mm (toolpath::grown_tool).
  const toolpath::Tool& tool() const { return tool_; }
  const GougeChecker& checker() const { return *checker_; }
  /// For a flat or bull end: throws core::InvalidInput ("tool.shape") when a pose's axis is not +z (to 1e-9).
  void check_vertical(const toolpath::Pose& pose, std::size_t index) const;

 private:
  std::optional<toolpath::DropContact> drop(const toolpath::Pose& pose) const;

  const GougeChecker* checker_;
  CheckOptions options_;
  toolpath::Tool tool_;
  bool ball_ = true;     ///< a ball end: checked by the exact distance of its centre; else by the drop (axis +z)
  double radius_ = 0.0;  ///< tool radius R [mm]
  double corner_ = 0.0;  ///< corner radius r: the CL point's height above the tip [mm]
  double lever_ = 0.0;
  std::vector<BodyPiece> pieces_;
  std::vector<toolpath::ToolPart> bodies_;  ///< bodies present, tip first
};

}  // namespace helicam::collision::detail
