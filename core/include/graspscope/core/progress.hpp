// Progress of long work on a terminal ("render views 12/100"); silent when stderr is not a
// terminal, so logs and CI output stay clean.
#pragma once

#include <cstddef>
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

  void advance(std::size_t steps = 1);

 private:
  void draw() const;
  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool enabled_;
};

}  // namespace graspscope
