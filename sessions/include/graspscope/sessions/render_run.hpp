// `render` as a library call: a built scene rendered from its own camera or from N randomised
// Dex-Net viewsphere views, with Dex-Net 2.0's depth noise when asked; each frame is handed to the
// caller as it is made (export writes it), so that N views never sit in memory together.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "graspscope/render/depth_noise.hpp"
#include "graspscope/render/renderer.hpp"
#include "graspscope/render/viewsphere.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/scene_spec.hpp"

namespace graspscope::sessions {

struct GRASPSCOPE_SESSIONS_API RenderSpec {
  int views = 0;  // 0: the scene's own camera; N: N viewsphere views about the first object
  render::ViewsphereRanges view_ranges;
  std::optional<render::DepthNoise> noise;
  std::uint64_t seed = 0;  // view i and its noise draw from RandomStream(seed).substream(i)
  render::RenderRequest request;
  bool progress = true;   // a progress bar over the views, on a terminal only
  void validate() const;  // Error naming the option out of range
};

struct RenderedView {
  int index = 0;
  render::Frame frame;                             // noise applied
  render::Scene scene;                             // the scene with this view's camera
  std::optional<render::ViewSample> view;          // with views
  std::optional<render::DepthNoiseApplied> noise;  // with noise
};

// Calls each(view) once per frame, in order; returns the renderer's description.
GRASPSCOPE_SESSIONS_API std::string render_views(
    const BuiltScene& built, const RenderSpec& spec,
    const std::function<void(const RenderedView&)>& each);

}  // namespace graspscope::sessions
