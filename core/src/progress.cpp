#include "graspscope/core/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace graspscope {
namespace {

std::string duration_text(double seconds) {
  char text[32];
  if (seconds < 60) {
    std::snprintf(text, sizeof text, "%.0f s", seconds);
  } else if (seconds < 3600) {
    std::snprintf(text, sizeof text, "%.0f min", std::round(seconds / 60));
  } else {
    std::snprintf(text, sizeof text, "%.1f h", seconds / 3600);
  }
  return text;
}

}  // namespace

bool Progress::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled) {
  if (enabled_) draw(true);
}

Progress::~Progress() {
  if (enabled_) std::fputc('\n', stderr);
}

void Progress::advance(std::size_t steps) {
  const std::lock_guard<std::mutex> lock(mutex_);
  done_ += steps;
  if (enabled_) draw(done_ >= total_);
}

std::string Progress::timing_text(double elapsed, std::size_t done, std::size_t total) {
  if (elapsed < 1.0 || done == 0 || done >= total) return "";
  const double left = elapsed * static_cast<double>(total - done) / static_cast<double>(done);
  return ", " + duration_text(elapsed) + " so far, about " + duration_text(left) + " left";
}

void Progress::draw(bool always) {
  const Clock::time_point now = Clock::now();
  if (!always && now - drawn_ < std::chrono::milliseconds(100)) return;
  drawn_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // \x1b[K clears what a longer earlier line left to the right.
  std::fprintf(stderr, "\r%s %zu/%zu%s\x1b[K", label_.c_str(), done_, total_,
               timing_text(elapsed, done_, total_).c_str());
  std::fflush(stderr);
}

}  // namespace graspscope
