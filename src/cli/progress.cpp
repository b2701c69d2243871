#include "progress.hpp"

#include <algorithm>
#include <cstdio>

#include <unistd.h>

#include <fmt/format.h>

namespace helicam::cli {

namespace {

constexpr auto kRedraw = std::chrono::milliseconds(200);
constexpr auto kPlainEvery = std::chrono::seconds(10);

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

ProgressDisplay::ProgressDisplay(bool enabled)
    : enabled_(enabled), terminal_(enabled && isatty(STDERR_FILENO) == 1), started_(std::chrono::steady_clock::now()),
      step_started_(started_), last_line_(started_) {
  if (enabled_) ticker_ = std::thread([this] { tick(); });
}

ProgressDisplay::~ProgressDisplay() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    if (terminal_ && step_.count > 0) std::fputs("\r\033[K", stderr);
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

void ProgressDisplay::step(const core::StepInfo& step) {
  if (!enabled_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  step_ = step;
  step_started_ = std::chrono::steady_clock::now();
  draw_locked(true);
}

void ProgressDisplay::line(const std::string& text) {
  if (!enabled_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (terminal_) std::fputs("\r\033[K", stderr);
  std::fprintf(stderr, "helicam: %s\n", text.c_str());
  if (terminal_ && step_.count > 0) draw_locked(false);
}

void ProgressDisplay::draw_locked(bool force_line) {
  if (step_.count <= 0) return;
  // Within the step: the share of its work done, when it counts its work.
  const std::uint64_t total = work_.total.load(std::memory_order_relaxed);
  const double within = total > 0 ? std::min(1.0, static_cast<double>(work_.done.load(std::memory_order_relaxed)) /
                                                      static_cast<double>(total))
                                   : 0.0;
  const std::string percent = total > 0 ? fmt::format(" {:.0f} %", 100.0 * within) : "";
  if (terminal_) {
    constexpr int kWidth = 30;
    const auto filled = static_cast<std::size_t>(kWidth * (step_.number - 1 + within) / step_.count);
    const std::string bar = std::string(filled, '#') + std::string(kWidth - filled, '.');
    std::fputs(fmt::format("\r\033[K[{}] {}/{} {}{} {:.0f} s", bar, step_.number, step_.count, step_.name, percent,
                           seconds_since(step_started_)).c_str(),
               stderr);
  } else if (force_line || std::chrono::steady_clock::now() - last_line_ >= kPlainEvery) {
    std::fputs(fmt::format("helicam: [{}/{}] {}{}\n", step_.number, step_.count, step_.name,
                           force_line ? "" : fmt::format(":{} {:.0f} s", percent, seconds_since(step_started_))).c_str(),
               stderr);
    last_line_ = std::chrono::steady_clock::now();
  }
  std::fflush(stderr);
}

void ProgressDisplay::tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!done_) {
    wake_.wait_for(lock, terminal_ ? std::chrono::duration_cast<std::chrono::milliseconds>(kRedraw)
                                   : std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::seconds(1)));
    if (!done_) draw_locked(false);
  }
}

}  // namespace helicam::cli
