// make_renderer(): each OpenGL back end lives in its own module beside this library
// (libgraspscope_osmesa.so, libgraspscope_egl.so), loaded on first use, so that only processes
// that render pay for Mesa and LLVM, and a machine without one of the two still renders with the
// other. The ray caster is part of this library.
#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "graspscope/core/error.hpp"
#include "graspscope/render/renderer.hpp"
#include "raycast_renderer.hpp"

namespace graspscope::render {
namespace {

using Factory = Renderer* (*)();

struct Module {
  const char* label;  // for messages
  const char* file;
  const char* entry;
  bool built;
};

#ifdef GRASPSCOPE_HAVE_OSMESA
constexpr bool kHaveOsMesa = true;
#else
constexpr bool kHaveOsMesa = false;
#endif
#ifdef GRASPSCOPE_HAVE_EGL
constexpr bool kHaveEgl = true;
#else
constexpr bool kHaveEgl = false;
#endif

const Module kOsMesaModule{"OSMesa", "libgraspscope_osmesa.so", "graspscope_make_osmesa_renderer",
                           kHaveOsMesa};
const Module kEglModule{"EGL", "libgraspscope_egl.so", "graspscope_make_egl_renderer", kHaveEgl};

// Beside the object that holds this code (the render library, or an executable linked
// statically), then its ../lib, then the loader's own search path. The module stays loaded.
Factory load_module(const Module& module) {
  if (!module.built)
    throw RunError(std::string("renderer: this build of graspscope has no ") + module.label +
                   " back end (CMake did not find its libraries)");
  std::string tried;
  std::vector<std::string> candidates;
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&load_module), &self) != 0 && self.dli_fname) {
    const std::filesystem::path dir = std::filesystem::path(self.dli_fname).parent_path();
    candidates.push_back((dir / module.file).string());
    candidates.push_back((dir.parent_path() / "lib" / module.file).string());
  }
  candidates.push_back(module.file);
  for (const std::string& path : candidates) {
    if (void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      if (auto* factory = reinterpret_cast<Factory>(dlsym(handle, module.entry))) return factory;
      tried += "; " + path + ": no " + module.entry;
      continue;
    }
    // dlerror() names the path and says why: no such file, no libOSMesa, another architecture.
    tried += std::string("; ") + dlerror();
  }
  throw RunError(std::string("renderer: cannot load the ") + module.label + " back end (" +
                 tried.substr(2) + ")");
}

// The module's factory, loaded once per process; a module that failed to load fails again with
// the same message.
std::unique_ptr<Renderer> from_module(const Module& module) {
  struct Loaded {
    std::once_flag once;
    Factory factory = nullptr;
    std::string error;
  };
  static Loaded osmesa, egl;
  Loaded& loaded = &module == &kOsMesaModule ? osmesa : egl;
  std::call_once(loaded.once, [&] {
    try {
      loaded.factory = load_module(module);
    } catch (const RunError& e) {
      loaded.error = e.what();
    }
  });
  if (loaded.factory == nullptr) throw RunError(loaded.error);
  return std::unique_ptr<Renderer>(loaded.factory());
}

}  // namespace

std::string render_backend_name(RenderBackend backend) {
  switch (backend) {
    case RenderBackend::kAuto:
      return "auto";
    case RenderBackend::kOsMesa:
      return "osmesa";
    case RenderBackend::kEgl:
      return "egl";
    case RenderBackend::kRayCast:
      return "raycast";
  }
  fail_invariant(__FILE__, __LINE__, "backend is a RenderBackend", "unknown renderer back end");
}

const std::vector<std::string>& render_backend_names() {
  static const std::vector<std::string> names = {"auto", "osmesa", "egl", "raycast"};
  return names;
}

RenderBackend parse_render_backend(const std::string& name, const std::string& source) {
  for (RenderBackend b : {RenderBackend::kAuto, RenderBackend::kOsMesa, RenderBackend::kEgl,
                          RenderBackend::kRayCast}) {
    if (render_backend_name(b) == name) return b;
  }
  throw Error(source + ": unknown renderer back end '" + name +
              "'; expected auto, osmesa, egl or raycast");
}

std::vector<RenderBackend> built_render_backends() {
  std::vector<RenderBackend> built;
  if (kHaveOsMesa) built.push_back(RenderBackend::kOsMesa);
  if (kHaveEgl) built.push_back(RenderBackend::kEgl);
  built.push_back(RenderBackend::kRayCast);
  return built;
}

std::unique_ptr<Renderer> make_renderer(RenderBackend backend) {
  switch (backend) {
    case RenderBackend::kOsMesa:
      return from_module(kOsMesaModule);
    case RenderBackend::kEgl:
      return from_module(kEglModule);
    case RenderBackend::kRayCast:
      return make_raycast_renderer();
    case RenderBackend::kAuto:
      for (const Module* module : {&kEglModule, &kOsMesaModule}) {
        if (!module->built) continue;
        try {
          return from_module(*module);
        } catch (const RunError&) {
          // Not on this machine (no libEGL_mesa, no DRI driver, no surfaceless platform): next.
        }
      }
      return make_raycast_renderer();
  }
  fail_invariant(__FILE__, __LINE__, "backend is a RenderBackend", "unknown renderer back end");
}

}  // namespace graspscope::render
