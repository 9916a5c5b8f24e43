#include "graspscope/batch/batch_runner.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>

#include "child_process.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/progress.hpp"

namespace graspscope::batch {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t item = 0;
  Clock::time_point start;
};

pid_t start_item(const std::vector<std::string>& command, const RunnerOptions& options,
                 const fs::path& log) {
  std::vector<std::string> args = {options.executable.string()};
  args.insert(args.end(), command.begin(), command.end());
  // A confusion computes on one thread; sessions and audits on the item's share of the cores.
  if (command.front() == "run" || command.front() == "audit") {
    args.push_back("--threads");
    args.push_back(std::to_string(options.threads_per_item));
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  create_output_folder(log.parent_path());
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) throw RunError(log.string() + ": cannot be written: " + std::strerror(errno));
  const int null_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls until exec: the child dies with the runner.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(log_fd, STDERR_FILENO);
    if (null_fd >= 0) ::dup2(null_fd, STDOUT_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(log_fd);
  if (null_fd >= 0) ::close(null_fd);
  if (pid < 0) throw RunError(std::string("cannot start an item: ") + std::strerror(errno));
  return pid;
}

class ProgressLine {
 public:
  ProgressLine(std::size_t total, bool bar) : total_(total), bar_(bar) {}
  ~ProgressLine() {
    if (bar_ && drawn_) std::fputc('\n', stderr);
  }

  void finished(const BatchItem& item, const std::optional<ItemFailure>& failure, double seconds,
                std::size_t done, std::size_t failed, std::size_t running) {
    // A failure is always said, on a terminal above the bar (drawn again below it).
    if (failure)
      std::fprintf(stderr, "%sgraspscope: batch: %s %s failed (exit %d): %s\n",
                   bar_ ? "\r\x1b[K" : "", item.id.c_str(), describe_item(item).c_str(),
                   failure->exit_code, failure->message.c_str());
    else if (!bar_)
      std::fprintf(stderr, "graspscope: batch: %s %s done in %.1f s\n", item.id.c_str(),
                   describe_item(item).c_str(), seconds);
    draw(done, failed, running);
  }

  void draw(std::size_t done, std::size_t failed, std::size_t running) {
    if (!bar_) return;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr, "\rbatch %zu/%zu: %zu done, %zu failed, %zu running%s\x1b[K",
                 done + failed, total_, done, failed, running,
                 Progress::timing_text(elapsed, done + failed, total_).c_str());
    std::fflush(stderr);
  }

 private:
  std::size_t total_;
  bool bar_;
  bool drawn_ = false;
  Clock::time_point start_ = Clock::now();
};

}  // namespace

std::vector<std::size_t> missing_items(const std::vector<BatchItem>& items,
                                       const BatchFolder& folder, const Shard& shard) {
  std::vector<std::size_t> missing;
  for (std::size_t i = shard.first(items.size()); i < shard.last(items.size()); ++i)
    if (!item_complete(items[i], folder)) missing.push_back(i);
  return missing;
}

RunnerSummary run_items(const std::vector<BatchItem>& items, const BatchFolder& folder,
                        const RunnerOptions& options) {
  RunnerSummary summary;
  summary.items = options.shard.last(items.size()) - options.shard.first(items.size());
  const std::vector<std::size_t> missing = missing_items(items, folder, options.shard);
  summary.skipped = summary.items - missing.size();
  // A failure recorded before the item completed (by another run of its shard) is out of date.
  for (std::size_t i = options.shard.first(items.size()), m = 0;
       i < options.shard.last(items.size()); ++i) {
    if (m < missing.size() && missing[m] == i) {
      ++m;
      continue;
    }
    std::error_code ec;
    fs::remove(folder.failure(items[i].id), ec);
  }
  std::deque<std::size_t> waiting(missing.begin(), missing.end());
  std::map<pid_t, Running> running;
  ProgressLine progress(missing.size(), options.progress_bar);
  progress.draw(0, 0, 0);
  const int jobs = std::max(options.jobs, 1);
  while (!waiting.empty() || !running.empty()) {
    while (!waiting.empty() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = waiting.front();
      waiting.pop_front();
      const pid_t pid =
          start_item(item_command(items[i], folder), options, folder.log(items[i].id));
      running[pid] = {i, Clock::now()};
    }
    progress.draw(summary.done, summary.failed, running.size());
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw RunError(std::string("waiting for the batch's items: ") + std::strerror(errno));
    }
    const auto found = running.find(pid);
    if (found == running.end()) continue;
    const Running finished = found->second;
    running.erase(found);
    const BatchItem& item = items[finished.item];
    const double seconds = std::chrono::duration<double>(Clock::now() - finished.start).count();
    std::optional<ItemFailure> failure;
    if (WIFSIGNALED(status)) {
      failure = ItemFailure{128 + WTERMSIG(status),
                            std::string("killed by signal ") + std::to_string(WTERMSIG(status)) +
                                " (" + strsignal(WTERMSIG(status)) + ")",
                            seconds};
    } else if (WEXITSTATUS(status) != 0) {
      std::string message;
      try {
        message = reason_line(read_file(folder.log(item.id)));
      } catch (const std::exception&) {
        // no log: the exit code below says what is known
      }
      if (message.empty()) message = "exited with " + std::to_string(WEXITSTATUS(status));
      failure = ItemFailure{WEXITSTATUS(status), message, seconds};
    } else if (!item_complete(item, folder)) {
      failure = ItemFailure{1, "exited 0 but left no complete output folder", seconds};
    }
    if (failure) {
      write_failure(folder, item.id, *failure);
      ++summary.failed;
    } else {
      std::error_code ec;
      fs::remove(folder.failure(item.id), ec);
      ++summary.done;
    }
    progress.finished(item, failure, seconds, summary.done, summary.failed, running.size());
  }
  return summary;
}

}  // namespace graspscope::batch
