#pragma once
// Progress of long commands on stderr: a bar redrawn in place when stderr is a terminal, plain lines at each
// step and every 10 s otherwise (logs, Slurm, CI). Quiet mode shows nothing.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "helicam/core/execution.hpp"

namespace helicam::cli {

class ProgressDisplay {
 public:
  /// `enabled` false (quiet) draws nothing.
  explicit ProgressDisplay(bool enabled);
  ~ProgressDisplay();
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

  /// The counter long steps count their work in: give it to core::Execution::work.
  core::WorkCounter* work() { return &work_; }
  /// The callback for core::Execution::on_step.
  void step(const core::StepInfo& step);
  /// A line of its own (batch: a job finished), drawn above the bar.
  void line(const std::string& text);

 private:
  void tick();
  void draw_locked(bool force_line);

  bool enabled_;
  bool terminal_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  core::StepInfo step_;
  core::WorkCounter work_;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point step_started_;
  std::chrono::steady_clock::time_point last_line_;
  std::thread ticker_;
};

}  // namespace helicam::cli
