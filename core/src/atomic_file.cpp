#include "graspscope/core/atomic_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <system_error>

#include "graspscope/core/error.hpp"

namespace graspscope {
namespace fs = std::filesystem;

namespace {

fs::path temporary_sibling(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  std::string name(1, '.');
  name.append(path.stem().string());
  name.append(".tmp").append(std::to_string(::getpid())).append("_");
  name.append(std::to_string(counter++)).append(path.extension().string());
  return path.parent_path() / name;
}

void ensure_parent(const fs::path& path) {
  const fs::path parent = path.parent_path();
  if (!parent.empty()) create_output_folder(parent);
}

// The rename would replace whatever path is: a device node, a FIFO, a socket or a folder is
// the user's, never an output.
void require_replaceable(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status) || fs::is_regular_file(status)) return;
  throw_file_error(path, fs::is_directory(status)
                             ? "is a folder; an output file would replace it"
                             : "exists and is not a regular file (a device, FIFO or socket); "
                               "an output file would replace it");
}

// Whether pid names a process that can still write: one that exists and has not exited. A killed
// writer stays a zombie until its parent (or PID 1, late on some machines) reaps it, and a
// zombie writes nothing more.
bool writer_running(long long pid) {
  if (pid <= 0 || pid > std::numeric_limits<pid_t>::max()) return false;
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!stat || !std::getline(stat, text)) return true;  // no /proc: trust kill()
  const std::size_t name_end = text.rfind(')');
  if (name_end == std::string::npos || name_end + 2 >= text.size()) return true;
  const char state = text[name_end + 2];
  return state != 'Z' && state != 'X';
}

}  // namespace

void create_output_folder(const fs::path& folder) {
  std::error_code ec;
  const auto status = fs::status(folder, ec);
  if (fs::exists(status) && !fs::is_directory(status))
    throw_file_error(folder, "is not a folder; cannot write into it");
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder, ec))
    throw_file_run_error(folder, "cannot create the output folder (" + ec.message() + ")");
}

void write_atomically(const fs::path& path, const std::function<void(const fs::path&)>& write_to) {
  if (path.empty()) throw Error("an output path is empty");
  require_replaceable(path);
  ensure_parent(path);
  const fs::path tmp = temporary_sibling(path);
  try {
    write_to(tmp);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec)
      throw_file_run_error(path, "cannot move the finished file into place (" + ec.message() + ")");
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

StagedFiles::~StagedFiles() {
  for (const auto& [staged, final_path] : staged_) {
    std::error_code ignored;
    fs::remove(staged, ignored);
  }
}

fs::path StagedFiles::stage(const fs::path& path) {
  if (path.empty()) throw Error("an output path is empty");
  require_replaceable(path);
  ensure_parent(path);
  staged_.emplace_back(temporary_sibling(path), path);
  return staged_.back().first;
}

void StagedFiles::commit() {
  for (const auto& [staged, final_path] : staged_) {
    std::error_code ec;
    fs::rename(staged, final_path, ec);
    if (ec)
      throw_file_run_error(final_path,
                           "cannot move the finished file into place (" + ec.message() + ")");
  }
  staged_.clear();
}

void remove_stale_temporaries(const fs::path& folder) {
  static const std::regex temporary(R"(^\..*\.tmp(\d{1,10})_\d+(\.[^.]*)?$)");
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file(ec) || !std::regex_match(name, m, temporary)) continue;
    if (!writer_running(std::stoll(m[1].str()))) fs::remove(entry.path(), ec);
  }
}

void write_file_atomically(const fs::path& path, std::string_view bytes) {
  write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw_file_run_error(path, "cannot open for writing (read-only folder?)");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw_file_run_error(path, "write failed (disk full?)");
  });
}

void require_readable_file(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw_file_error(path, "no such file");
  if (fs::is_directory(status)) throw_file_error(path, "is a folder, expected a file");
  if (!fs::is_regular_file(status)) throw_file_error(path, "is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_file_error(path, "cannot be opened for reading");
}

std::string read_file(const fs::path& path) {
  require_readable_file(path);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw_file_run_error(path, "read failed");
  return std::move(buffer).str();
}

}  // namespace graspscope
