// Running another program to its end and keeping what it printed (sbatch for the Slurm
// submission, `graspscope audit merge` for an audit in parts), and the reason a graspscope
// process gave for failing.
#pragma once

#include <string>
#include <vector>

namespace graspscope::batch {

struct Captured {
  int status = 0;   // as waitpid gives it
  std::string out;  // stdout and stderr together
  bool exited_with(int code) const;
};

// The last line of what graspscope printed on stderr, its one-line reason for an exit 1 or 2: the
// last state of a line redrawn with \r, without the "graspscope: " in front.
std::string reason_line(std::string output);

// Runs command (its program found on PATH) to its end. RunError when it cannot be started
// (exit 127: "PROGRAM was not found", with `missing` added to say what to install).
Captured run_captured(const std::vector<std::string>& command, const std::string& missing);

}  // namespace graspscope::batch
