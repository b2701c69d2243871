#pragma once
// The per-position check shared by check_toolpath, the responses and the clearance callback.

#include <vector>

#include "helicam/collision/check_toolpath.hpp"
#include "helicam/collision/gouge_checker.hpp"
#include "helicam/collision/tool_body.hpp"

namespace helicam::collision::detail {

class Evaluator {
 public:
  /// Validates options and tool; throws core::InvalidInput naming the key.
  Evaluator(const GougeChecker& checker, const toolpath::Tool& tool, const CheckOptions& options);

  /// Every event and body clearance at one tool position.
  PositionCheck evaluate(const toolpath::Pose& pose) const;
  /// Early-exit version: true when the position has no event at all.
  bool clear(const toolpath::Pose& pose) const;
  /// min (distance - radius) of the non-cutting bodies to the part and of every body to the obstacles [mm],
  /// capped at clearance + report range.
  double body_clearance(const toolpath::Pose& pose) const;

  double ball_radius_mm() const { return radius_; }
  /// Distance from the ball centre to the farthest station of the tool [mm].
  double lever_mm() const { return lever_; }
  const CheckOptions& options() const { return options_; }
  const GougeChecker& checker() const { return *checker_; }

 private:
  const GougeChecker* checker_;
  CheckOptions options_;
  double radius_ = 0.0;
  double lever_ = 0.0;
  std::vector<BodyPiece> pieces_;
  std::vector<toolpath::ToolPart> bodies_;  ///< bodies present, tip first
};

}  // namespace helicam::collision::detail
