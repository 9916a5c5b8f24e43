#include "child_process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string_view>

#include "graspscope/core/error.hpp"

namespace graspscope::batch {

std::string reason_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' '))
    text.pop_back();
  const std::size_t start = text.find_last_of('\n');
  std::string line = start == std::string::npos ? text : text.substr(start + 1);
  if (const std::size_t cr = line.find_last_of('\r'); cr != std::string::npos)
    line = line.substr(cr + 1);
  const std::string_view own = "graspscope: ";
  if (line.rfind(own, 0) == 0) line.erase(0, own.size());
  return line;
}

bool Captured::exited_with(int code) const {
  return WIFEXITED(status) && WEXITSTATUS(status) == code;
}

Captured run_captured(const std::vector<std::string>& command, const std::string& missing) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0)
    throw RunError(std::string("cannot run ") + command.front() + ": " + std::strerror(errno));
  std::vector<std::string> args = command;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDOUT_FILENO);
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  Captured captured;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    captured.out.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  if (pid < 0)
    throw RunError(std::string("cannot run ") + command.front() + ": " + std::strerror(errno));
  while (::waitpid(pid, &captured.status, 0) < 0 && errno == EINTR) {
  }
  if (captured.exited_with(127))
    throw RunError(command.front() + " was not found" + (missing.empty() ? "" : ": " + missing));
  return captured;
}

}  // namespace graspscope::batch
