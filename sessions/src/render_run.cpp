#include "graspscope/sessions/render_run.hpp"

#include <algorithm>

#include "graspscope/core/progress.hpp"
#include "graspscope/core/random_stream.hpp"

namespace graspscope::sessions {

void RenderSpec::validate() const {
  view_ranges.validate("views");
  if (noise) noise->validate("noise");
}

std::string render_views(const BuiltScene& built, const RenderSpec& spec,
                         const std::function<void(const RenderedView&)>& each) {
  spec.validate();
  auto renderer = render::make_renderer(built.backend);
  // Views look at the first object's centre of mass (plus the sampled offset).
  const Eigen::Vector2d object_xy =
      built.objects.empty()
          ? Eigen::Vector2d::Zero()
          : Eigen::Vector2d(
                (built.scene.objects[0].pose * built.objects[0].mass.center_of_mass).head<2>());
  const RandomStream root(spec.seed);
  const int frames = std::max(spec.views, 1);
  Progress progress("render views", static_cast<std::size_t>(frames),
                    spec.progress && spec.views > 0 && Progress::stderr_is_terminal());
  RenderedView view;
  view.scene = built.scene;
  for (int i = 0; i < frames; ++i) {
    RandomStream random = root.substream(static_cast<std::uint64_t>(i));
    view.index = i;
    if (spec.views > 0) {
      view.view = render::sample_view(spec.view_ranges, object_xy, random);
      view.scene.camera_pose = view.view->camera_pose;
      view.scene.camera_pose.from_frame = view.scene.intrinsics.frame;
    }
    view.frame = renderer->render(view.scene, spec.request);
    if (spec.noise && !view.frame.depth.empty())
      view.noise = render::apply_depth_noise(view.frame.depth, *spec.noise, random);
    each(view);
    progress.advance();
  }
  return renderer->description();
}

}  // namespace graspscope::sessions
