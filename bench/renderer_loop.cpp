// The render loop of graspscope's own back ends, timed as bench_raw_osmesa times its loop: the
// mesh (any format graspscope reads) alone at the origin, 640 x 480, fx = fy = 525, N seeded
// random look-at cameras 0.65-0.75 m away (the raw loop's sequence), depth only, one untimed
// warm-up frame. Prints "frames=N seconds=S fps=F" on stdout, the back end's description and the
// last frame's hit pixels on stderr.
//
// Usage: bench_renderer_loop MESH N BACKEND   (BACKEND: osmesa, egl, raycast or auto)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <opencv2/core.hpp>
#include <random>

#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/renderer.hpp"

int main(int argc, char** argv) {
  namespace render = graspscope::render;
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s MESH N BACKEND\n", argv[0]);
    return 2;
  }
  const long frames = std::strtol(argv[2], nullptr, 10);
  if (frames <= 0) {
    std::fprintf(stderr, "N must be a positive integer\n");
    return 2;
  }
  try {
    const auto backend = render::parse_render_backend(argv[3], "BACKEND");
    render::Scene scene;
    scene.table.enabled = false;
    scene.intrinsics = render::primesense_intrinsics();
    render::SceneObject object;
    object.mesh = std::make_shared<const render::TriangleMesh>(render::load_mesh(argv[1]).mesh);
    scene.objects.push_back(object);
    render::RenderRequest request;
    request.color = false;
    request.mask = false;
    const std::unique_ptr<render::Renderer> renderer = render::make_renderer(backend);

    std::mt19937_64 rng(12345);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> jitter(-0.05, 0.05);
    render::Frame frame;
    auto render_one = [&] {
      Eigen::Vector3d direction(gauss(rng), gauss(rng), gauss(rng));
      const double r = 0.7 + jitter(rng);
      scene.camera_pose = render::look_at(direction.normalized() * r, Eigen::Vector3d::Zero());
      frame = renderer->render(scene, request);
    };
    render_one();  // warm-up, not timed
    const auto start = std::chrono::steady_clock::now();
    for (long i = 0; i < frames; ++i) render_one();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "renderer=%s last_frame_hit_pixels=%d\n", renderer->description().c_str(),
                 cv::countNonZero(frame.depth > 0));
    std::printf("frames=%ld seconds=%.4f fps=%.2f\n", frames, seconds,
                seconds > 0.0 ? static_cast<double>(frames) / seconds : 0.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_renderer_loop: %s\n", e.what());
    return 1;
  }
  return 0;
}
