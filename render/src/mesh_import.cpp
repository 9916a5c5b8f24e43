#include "mesh_import.hpp"

#include <assimp/DefaultIOSystem.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "graspscope/core/error.hpp"
#include "mesh_header_check.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GRASPSCOPE_HAS_SANITIZER_DEATH_CALLBACK 1
#endif
#elif defined(__SANITIZE_ADDRESS__)
#define GRASPSCOPE_HAS_SANITIZER_DEATH_CALLBACK 1
#endif
#ifdef GRASPSCOPE_HAS_SANITIZER_DEATH_CALLBACK
#include <sanitizer/common_interface_defs.h>
#endif

namespace graspscope::render {
namespace fs = std::filesystem;
namespace {

// The mesh itself and regular files in its folder or below; never a material library (only
// geometry is read), a device, a FIFO or a file elsewhere (an OBJ's `mtllib ../../etc/passwd`).
class ConfinedIoSystem : public Assimp::DefaultIOSystem {
 public:
  explicit ConfinedIoSystem(const fs::path& mesh)
      : mesh_(fs::weakly_canonical(fs::absolute(mesh))), folder_(mesh_.parent_path()) {}

  bool Exists(const char* file) const override {
    return allowed(file) && DefaultIOSystem::Exists(file);
  }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!allowed(file) || std::string_view(mode).find_first_of("wa+") != std::string_view::npos)
      return nullptr;
    return DefaultIOSystem::Open(file, mode);
  }

 private:
  bool allowed(const char* file) const {
    std::error_code ec;
    const fs::path path = fs::weakly_canonical(fs::absolute(file, ec), ec);
    if (ec) return false;
    if (path != mesh_) {
      if (lowercase_extension(path) == ".mtl") return false;
      const auto [end, rest] = std::mismatch(folder_.begin(), folder_.end(), path.begin());
      if (end != folder_.end()) return false;
    }
    return fs::is_regular_file(fs::status(path, ec));
  }

  fs::path mesh_, folder_;
};

// The importer's reason, without what it quotes of the file ('...' or "...") and within one
// short line.
std::string importer_reason(std::string reason) {
  const auto quote = reason.find_first_of("'\"`<");
  if (quote != std::string::npos) reason.resize(quote);
  while (!reason.empty() &&
         std::string_view(" :,.-\n\r\t").find(reason.back()) != std::string_view::npos)
    reason.pop_back();
  if (reason.size() > 160) reason.resize(160);
  return reason.empty() ? "not a mesh file assimp can read" : reason;
}

void collect_triangles(const aiScene& scene, const fs::path& path,
                       std::vector<Eigen::Vector3d>* corners) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw_file_error(path, "vertex " + std::to_string(v) + " of mesh " + std::to_string(m) +
                                   " is not finite");
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      for (unsigned k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices)
          throw_file_error(path, "face " + std::to_string(f) + " refers to a missing vertex");
        const aiVector3D& p = mesh.mVertices[face.mIndices[k]];
        corners->emplace_back(p.x, p.y, p.z);
      }
    }
  }
}

// The child's answer on the pipe: a status byte, then an error message or the corners.
constexpr char kCorners = 'C';
constexpr char kRefused = 'E';

bool write_all(int fd, const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// The importer's memory: what the process maps now plus 2 GiB and 100 bytes per byte of the file,
// so that a count the header checks do not know (a Collada array's) cannot take the machine's
// memory; past it the importer fails (bad_alloc), and the file is refused.
void limit_memory(const fs::path& path) {
  long pages = 0;
  if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(statm, "%ld", &pages) != 1) pages = 0;
    std::fclose(statm);
  }
  std::error_code ec;
  const double file = static_cast<double>(fs::file_size(path, ec));
  const double limit = static_cast<double>(pages) * static_cast<double>(::sysconf(_SC_PAGESIZE)) +
                       2.0 * (1ull << 30) + 100.0 * (ec ? 0.0 : file);
  rlimit memory{};
  if (::getrlimit(RLIMIT_AS, &memory) != 0) return;
  if (memory.rlim_max == RLIM_INFINITY || limit < static_cast<double>(memory.rlim_max)) {
    memory.rlim_cur = static_cast<rlim_t>(limit);
    ::setrlimit(RLIMIT_AS, &memory);
  }
}

[[noreturn]] void run_child(const fs::path& path, int fd) {
  // A crash here is the parent's to report: default signal dispositions, no sanitizer or fuzzer
  // report of someone else's bug.
  for (const int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) ::signal(sig, SIG_DFL);
  // The importer's own assertions print: the parent's one line says what happened.
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
  }
#ifdef GRASPSCOPE_HAS_SANITIZER_DEATH_CALLBACK
  __sanitizer_set_death_callback([] { ::_exit(70); });
#endif
  limit_memory(path);
  std::string answer;
  try {
    Assimp::Importer importer;
    importer.SetIOHandler(new ConfinedIoSystem(path));
    const aiScene* scene =
        importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices |
                                             aiProcess_ValidateDataStructure);
    if (scene == nullptr) {
      answer = kRefused + path.string() +
               ": cannot read mesh: " + importer_reason(importer.GetErrorString());
    } else {
      std::vector<Eigen::Vector3d> corners;
      collect_triangles(*scene, path, &corners);
      answer.push_back(kCorners);
      answer.append(reinterpret_cast<const char*>(corners.data()),
                    corners.size() * sizeof(Eigen::Vector3d));
    }
  } catch (const Error& e) {
    answer = kRefused + std::string(e.what());
  } catch (const std::exception&) {
    answer = kRefused + path.string() + ": cannot read mesh: the importer failed on it";
  }
  ::_exit(write_all(fd, answer.data(), answer.size()) ? 0 : 71);
}

}  // namespace

std::vector<Eigen::Vector3d> import_triangle_corners(const fs::path& path, double time_limit) {
  int fds[2];
  if (::pipe(fds) != 0) throw RunError("cannot start the mesh importer: no pipe");
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw RunError("cannot start the mesh importer: fork failed");
  }
  if (child == 0) {
    ::close(fds[0]);
    run_child(path, fds[1]);
  }
  ::close(fds[1]);
  std::string answer;
  bool timed_out = false;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(time_limit);
  char buffer[1 << 16];
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw_file_error(path, "the mesh importer did not finish within " +
                               std::to_string(static_cast<int>(time_limit)) +
                               " s (a malformed file, or a file it waits on)");
  const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!clean || answer.empty()) {
    const std::string how = WIFSIGNALED(status)
                                ? "crashed (signal " + std::to_string(WTERMSIG(status)) + ")"
                                : "failed";
    throw_file_error(
        path, "cannot read mesh: the importer (assimp) " + how + " on this file; it is malformed");
  }
  if (answer[0] == kRefused) throw Error(answer.substr(1));
  const std::size_t bytes = answer.size() - 1;
  if (answer[0] != kCorners || bytes % sizeof(Eigen::Vector3d) != 0)
    throw_file_error(path, "cannot read mesh: the importer gave a broken answer");
  std::vector<Eigen::Vector3d> corners(bytes / sizeof(Eigen::Vector3d));
  // A file of no triangles answers no corners (the caller refuses it): nothing to copy, and
  // memcpy may not be handed the empty vector's null data.
  if (bytes > 0) std::memcpy(static_cast<void*>(corners.data()), answer.data() + 1, bytes);
  return corners;
}

}  // namespace graspscope::render
