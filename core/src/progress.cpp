#include "graspscope/core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace graspscope {

bool Progress::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled) {
  if (enabled_) draw();
}

Progress::~Progress() {
  if (enabled_) std::fputc('\n', stderr);
}

void Progress::advance(std::size_t steps) {
  done_ += steps;
  if (enabled_) draw();
}

void Progress::draw() const {
  std::fprintf(stderr, "\r%s %zu/%zu", label_.c_str(), done_, total_);
  std::fflush(stderr);
}

}  // namespace graspscope
