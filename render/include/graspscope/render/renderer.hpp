// Off-screen rendering of a scene into exact metric depth, a shaded colour image and an object-id
// mask. Back ends sit behind this one interface: OpenGL 3.3 on Mesa through OSMesa or EGL's
// surfaceless platform (Mesa >= 25.1 has no OSMesa), each a module loaded on first use, and a ray
// caster on Embree that needs no OpenGL at all.
#pragma once

#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/render/scene.hpp"

namespace graspscope::render {

struct Frame {
  cv::Mat depth;  // H x W float32, metres along the optical axis (camera z); 0 where nothing is hit
  cv::Mat color;  // H x W 8-bit BGR, Lambertian shading under a head light
  cv::Mat mask;   // H x W uint16 object ids; 0 = table or background
};

struct RenderRequest {
  bool depth = true;
  bool color = true;
  bool mask = true;
  bool table = true;  // false: render the objects alone, as if the table were transparent
};

class GRASPSCOPE_RENDER_API Renderer {
 public:
  virtual ~Renderer() = default;
  virtual Frame render(const Scene& scene, const RenderRequest& request = {}) = 0;
  // e.g. "OSMesa, llvmpipe (LLVM 15.0.6, 256 bits)", "ray cast (Embree 3.13.5, 2 threads)".
  virtual std::string description() const = 0;
};

// kAuto: EGL where it loads and makes a context, else OSMesa, else the ray caster (always built).
enum class RenderBackend { kAuto, kOsMesa, kEgl, kRayCast };

// "auto", "osmesa", "egl", "raycast": the names of --backend and the session key.
GRASPSCOPE_RENDER_API std::string render_backend_name(RenderBackend backend);
GRASPSCOPE_RENDER_API const std::vector<std::string>& render_backend_names();
// Error naming source and the names allowed when name is none of them.
GRASPSCOPE_RENDER_API RenderBackend parse_render_backend(const std::string& name,
                                                         const std::string& source);

// The back ends this build holds (not kAuto): the ray caster always, OSMesa and EGL when their
// modules were built (CMake found libOSMesa, libEGL and libOpenGL).
GRASPSCOPE_RENDER_API std::vector<RenderBackend> built_render_backends();

// Throws RunError when the back end was not built, its module does not load or no off-screen
// context can be created (for kAuto: when none of them works).
GRASPSCOPE_RENDER_API std::unique_ptr<Renderer> make_renderer(
    RenderBackend backend = RenderBackend::kAuto);

}  // namespace graspscope::render
