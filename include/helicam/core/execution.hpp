#pragma once
/// \file How a long computation runs: how many threads it may use, whom it tells which step it is at, and
/// the flag that asks it to stop. Library code never prints; it reports steps through `on_step` and the
/// caller draws progress.

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

namespace helicam::core {

/// A step of a computation as it starts: its 1-based number among `count` steps and a short name.
struct StepInfo {
  int number = 0;
  int count = 0;
  std::string name;  ///< e.g. "check gear_finish"
};

/// The computation was asked to stop (Ctrl-C) and did so at a step boundary; nothing was published.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("interrupted") {}
};

struct Execution {
  int threads = 0;                          ///< threads for parallel steps; 0: all hardware threads
  std::function<void(const StepInfo&)> on_step;  ///< told at the start of every step (may be empty)
  const std::atomic<bool>* stop = nullptr;  ///< when set and true, the computation stops at the next step

  /// Starts a step: throws Cancelled when asked to stop, else tells `on_step`.
  void begin_step(const StepInfo& step) const {
    if (stop && stop->load()) throw Cancelled();
    if (on_step) on_step(step);
  }
};

}  // namespace helicam::core
