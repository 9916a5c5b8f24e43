// The OpenGL 3.3 core drawing shared by every back end: shaders, an off-screen framebuffer with
// float depth, colour and object-id attachments, and meshes uploaded once and reused across
// frames. Needs a current GL context (the back end's job).
#pragma once

#include <memory>
#include <unordered_map>

#include "graspscope/render/renderer.hpp"

namespace graspscope::render {

class GlSceneDrawer {
 public:
  GlSceneDrawer();
  ~GlSceneDrawer();
  GlSceneDrawer(const GlSceneDrawer&) = delete;
  GlSceneDrawer& operator=(const GlSceneDrawer&) = delete;

  Frame draw(const Scene& scene, const RenderRequest& request);

 private:
  struct GpuMesh {
    std::shared_ptr<const TriangleMesh> source;  // keeps the cache key alive
    unsigned vao = 0, vertex_buffer = 0, index_buffer = 0;
    int index_count = 0;
  };
  const GpuMesh& upload(const std::shared_ptr<const TriangleMesh>& mesh);
  void ensure_framebuffer(int width, int height);
  void release_framebuffer();

  unsigned program_ = 0;
  int model_view_location_ = -1, projection_location_ = -1, albedo_location_ = -1,
      ambient_location_ = -1, id_location_ = -1;
  unsigned framebuffer_ = 0, depth_target_ = 0, color_target_ = 0, id_target_ = 0, z_buffer_ = 0;
  int width_ = 0, height_ = 0;
  std::unordered_map<const TriangleMesh*, GpuMesh> meshes_;
  std::shared_ptr<const TriangleMesh> table_;
};

}  // namespace graspscope::render
