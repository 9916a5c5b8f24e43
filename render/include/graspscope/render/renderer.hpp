// Off-screen rendering of a scene into exact metric depth, a shaded colour image and an object-id
// mask. Back ends (OSMesa now; EGL surfaceless planned, since Mesa >= 25.1 has no OSMesa) sit
// behind this one interface.
#pragma once

#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>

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
  // e.g. "OSMesa, llvmpipe (LLVM 15.0.6, 256 bits)".
  virtual std::string description() const = 0;
};

enum class RenderBackend { kOsMesa };

// Throws RunError when no off-screen context can be created or the back end does not load.
GRASPSCOPE_RENDER_API std::unique_ptr<Renderer> make_renderer(
    RenderBackend backend = RenderBackend::kOsMesa);

}  // namespace graspscope::render
