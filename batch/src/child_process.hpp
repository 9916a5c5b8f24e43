// Running another program to its end and keeping what it printed: sbatch for the Slurm
// submission, `graspscope audit merge` for an audit in parts.
#pragma once

#include <string>
#include <vector>

namespace graspscope::batch {

struct Captured {
  int status = 0;   // as waitpid gives it
  std::string out;  // stdout and stderr together
  bool exited_with(int code) const;
};

// Runs command (its program found on PATH) to its end. RunError when it cannot be started
// (exit 127: "PROGRAM was not found", with `missing` added to say what to install).
Captured run_captured(const std::vector<std::string>& command, const std::string& missing);

}  // namespace graspscope::batch
