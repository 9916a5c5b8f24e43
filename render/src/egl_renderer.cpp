// The EGL back end: an OpenGL 3.3 core context on EGL's surfaceless platform
// (EGL_MESA_platform_surfaceless), with no window, display server or /dev/dri: Mesa's llvmpipe on
// a CPU, the GPU's driver where its vendor library is installed. Drawing is GlSceneDrawer's.
// OSMesa's successor (Mesa 25.1 removed OSMesa). Built as the module libgraspscope_egl.so, loaded
// only by processes that render.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include "gl_scene_drawer.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/heap_policy.hpp"
#include "graspscope/render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>

namespace graspscope::render {
namespace {

bool has_extension(const char* extensions, const char* name) {
  if (extensions == nullptr) return false;
  const std::size_t length = std::strlen(name);
  for (const char* at = std::strstr(extensions, name); at != nullptr;
       at = std::strstr(at + length, name)) {
    if ((at == extensions || at[-1] == ' ') && (at[length] == ' ' || at[length] == '\0'))
      return true;
  }
  return false;
}

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  return std::string("renderer: EGL: ") + what + " failed (error " + code + ")";
}

class EglRenderer final : public Renderer {
 public:
  EglRenderer() {
    // As for OSMesa: llvmpipe's per-frame buffers stay in the heap (bench/render_views.sh).
    keep_large_buffers_in_heap();
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client, "EGL_MESA_platform_surfaceless"))
      throw RunError("renderer: EGL has no surfaceless platform (EGL_MESA_platform_surfaceless)");
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_display == nullptr) throw RunError("renderer: EGL has no eglGetPlatformDisplayEXT");
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw RunError(egl_error("eglGetPlatformDisplayEXT"));
    {
      std::lock_guard lock(display_users_mutex);
      if (!eglInitialize(display_, nullptr, nullptr)) throw RunError(egl_error("eglInitialize"));
      ++display_users;
    }
    try {
      const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
      for (const char* needed : {"EGL_KHR_no_config_context", "EGL_KHR_surfaceless_context"}) {
        if (!has_extension(extensions, needed))
          throw RunError(std::string("renderer: EGL has no ") + needed);
      }
      if (!eglBindAPI(EGL_OPENGL_API)) throw RunError(egl_error("eglBindAPI(EGL_OPENGL_API)"));
      const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                   3,
                                   EGL_CONTEXT_MINOR_VERSION,
                                   3,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                   EGL_NONE};
      context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
      if (context_ == EGL_NO_CONTEXT)
        throw RunError(egl_error("eglCreateContext (OpenGL 3.3 core)"));
      const Current current(*this);
      const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
      description_ = std::string("EGL, ") + (renderer != nullptr ? renderer : "unknown renderer");
      drawer_ = std::make_unique<GlSceneDrawer>();
    } catch (...) {
      release();
      throw;
    }
  }

  ~EglRenderer() override {
    {
      const Current current(*this);  // the drawer deletes its GL objects in this context
      drawer_.reset();
    }
    release();
  }

  Frame render(const Scene& scene, const RenderRequest& request) override {
    const Current current(*this);
    return drawer_->draw(scene, request);
  }

  std::string description() const override { return description_; }

 private:
  // The context is current only while this renderer works: EGL's Mesa and OSMesa's are two
  // copies of Mesa that share one current context per thread (libglapi), and neither may find
  // the other's context current when it binds or unbinds its own.
  class Current {
   public:
    explicit Current(EglRenderer& r) : display_(r.display_) {
      if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, r.context_))
        throw RunError(egl_error("eglMakeCurrent (surfaceless)"));
    }
    ~Current() { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }
    Current(const Current&) = delete;
    Current& operator=(const Current&) = delete;

   private:
    EGLDisplay display_;
  };

  // The surfaceless display is one per process, shared by every EGL renderer in it, and
  // eglTerminate ends it for all of them: the last one to go terminates it.
  void release() {
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    std::lock_guard lock(display_users_mutex);
    if (--display_users == 0) eglTerminate(display_);
  }

  static inline std::mutex display_users_mutex;
  static inline int display_users = 0;

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string description_;
  std::unique_ptr<GlSceneDrawer> drawer_;
};

}  // namespace
}  // namespace graspscope::render

// The entry point make_renderer() looks up after loading this module (renderer_loader.cpp).
extern "C" __attribute__((visibility("default"))) graspscope::render::Renderer*
graspscope_make_egl_renderer() {
  return new graspscope::render::EglRenderer();
}
