// Progress of long work on a terminal ("audit shards 120/6700, 14 s so far, about 12 min
// left"); silent when stderr is not a terminal, so logs and CI output stay clean. Redrawn at
// most ten times a second, so that many small steps cost nothing.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

#include "graspscope/core/export.hpp"

namespace graspscope {

class GRASPSCOPE_CORE_API Progress {
 public:
  // Draws only when enabled; pass stderr_is_terminal() (or false) for the usual behaviour.
  Progress(std::string label, std::size_t total, bool enabled);
  static bool stderr_is_terminal();
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t steps = 1);  // from any thread

  // ", 14 s so far, about 12 min left" once a second has passed and some but not all steps are
  // done (the rest assumed to go at the rate so far); else empty.
  static std::string timing_text(double elapsed_seconds, std::size_t done, std::size_t total);

 private:
  using Clock = std::chrono::steady_clock;
  void draw(bool always);
  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool enabled_;
  Clock::time_point start_ = Clock::now(), drawn_{};
  std::mutex mutex_;
};

}  // namespace graspscope
