// The OSMesa back end: a core-profile OpenGL 3.3 context on Mesa's software rasteriser
// (llvmpipe); drawing is GlSceneDrawer's. Built as the module libgraspscope_osmesa.so, loaded
// only by processes that render: Mesa and LLVM cost every process 85 ms of start-up otherwise.
#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>

#include <vector>

#include "gl_scene_drawer.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/heap_policy.hpp"
#include "graspscope/render/renderer.hpp"

namespace graspscope::render {
namespace {

class OsMesaRenderer final : public Renderer {
 public:
  OsMesaRenderer() {
    // llvmpipe's per-frame buffers, faulted in again every frame otherwise, made 10k-triangle
    // frames over 2x slower (bench/render_views.sh).
    keep_large_buffers_in_heap();
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr)
      throw RunError("renderer: OSMesa could not create an OpenGL 3.3 core context");
    // Drawing goes to an off-screen framebuffer object; the context buffer only has to exist.
    buffer_.resize(kBufferSide * kBufferSide * 4);
    try {
      const Current current(*this);
      const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
      description_ =
          std::string("OSMesa, ") + (renderer != nullptr ? renderer : "unknown renderer");
      drawer_ = std::make_unique<GlSceneDrawer>();
    } catch (...) {
      OSMesaDestroyContext(context_);
      throw;
    }
  }

  ~OsMesaRenderer() override {
    {
      const Current current(*this);  // the drawer deletes its GL objects in this context
      drawer_.reset();
    }
    OSMesaDestroyContext(context_);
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
    explicit Current(OsMesaRenderer& r) {
      if (!OSMesaMakeCurrent(r.context_, r.buffer_.data(), GL_UNSIGNED_BYTE, kBufferSide,
                             kBufferSide))
        throw RunError("renderer: OSMesaMakeCurrent failed");
    }
    ~Current() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
    Current(const Current&) = delete;
    Current& operator=(const Current&) = delete;
  };

  static constexpr int kBufferSide = 16;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
  std::string description_;
  std::unique_ptr<GlSceneDrawer> drawer_;
};

}  // namespace
}  // namespace graspscope::render

// The entry point make_renderer() looks up after loading this module (renderer_loader.cpp).
extern "C" __attribute__((visibility("default"))) graspscope::render::Renderer*
graspscope_make_osmesa_renderer() {
  return new graspscope::render::OsMesaRenderer();
}
