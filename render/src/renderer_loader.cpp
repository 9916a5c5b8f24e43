// make_renderer(): the OSMesa back end lives in its own module (libgraspscope_osmesa.so, beside
// this library), loaded on first use, so that only processes that render pay for Mesa and LLVM.
#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "graspscope/core/error.hpp"
#include "graspscope/render/renderer.hpp"

namespace graspscope::render {
namespace {

constexpr char kModule[] = "libgraspscope_osmesa.so";
constexpr char kEntry[] = "graspscope_make_osmesa_renderer";
using Factory = Renderer* (*)();

// Beside the object that holds this code (the render library, or an executable linked
// statically), then its ../lib, then the loader's own search path. The module stays loaded.
Factory load_osmesa_module() {
  std::string tried;
  std::vector<std::string> candidates;
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&load_osmesa_module), &self) != 0 && self.dli_fname) {
    const std::filesystem::path dir = std::filesystem::path(self.dli_fname).parent_path();
    candidates.push_back((dir / kModule).string());
    candidates.push_back((dir.parent_path() / "lib" / kModule).string());
  }
  candidates.push_back(kModule);
  for (const std::string& path : candidates) {
    if (void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      if (auto* factory = reinterpret_cast<Factory>(dlsym(handle, kEntry))) return factory;
      tried += "; " + path + ": no " + kEntry;
      continue;
    }
    // dlerror() names the path and says why: no such file, no libOSMesa, another architecture.
    tried += std::string("; ") + dlerror();
  }
  throw RunError("renderer: cannot load the OSMesa back end (" + tried.substr(2) + ")");
}

}  // namespace

std::unique_ptr<Renderer> make_renderer(RenderBackend backend) {
  switch (backend) {
    case RenderBackend::kOsMesa: {
      static std::once_flag once;
      static Factory factory = nullptr;
      std::call_once(once, [] { factory = load_osmesa_module(); });
      return std::unique_ptr<Renderer>(factory());
    }
  }
  fail_invariant(__FILE__, __LINE__, "backend is a RenderBackend", "unknown renderer back end");
}

}  // namespace graspscope::render
