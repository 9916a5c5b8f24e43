#include "gl_scene_drawer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "gl_projection.hpp"
#include "graspscope/core/error.hpp"
#include "scene_shading.hpp"

namespace graspscope::render {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 model_view;  // object -> camera (x right, y down, z along the optical axis)
uniform mat4 projection;
out vec3 camera_position;
void main() {
  vec4 p = model_view * vec4(position, 1.0);
  camera_position = p.xyz;
  gl_Position = projection * p;
}
)";

// Depth is written from the interpolated camera-frame z, so it is exact to float precision,
// independent of the z-buffer's resolution (which only orders the surfaces).
constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 camera_position;
uniform vec3 albedo;
uniform float ambient;
uniform uint object_id;
layout(location = 0) out float depth_out;
layout(location = 1) out vec4 color_out;
layout(location = 2) out uint id_out;
void main() {
  depth_out = camera_position.z;
  vec3 normal = normalize(cross(dFdx(camera_position), dFdy(camera_position)));
  float lambert = abs(dot(normal, normalize(camera_position)));
  color_out = vec4(albedo * (ambient + (1.0 - ambient) * lambert), 1.0);
  id_out = object_id;
}
)";

unsigned compile(GLenum kind, const char* source) {
  const unsigned shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  int ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw RunError(std::string("renderer: shader compilation failed: ") + log);
  }
  return shader;
}

std::shared_ptr<const TriangleMesh> unit_table() {
  auto table = std::make_shared<TriangleMesh>();
  table->vertices = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  table->triangles = {{0, 1, 2}, {0, 2, 3}};
  return table;
}

}  // namespace

GlSceneDrawer::GlSceneDrawer() : table_(unit_table()) {
  const unsigned vs = compile(GL_VERTEX_SHADER, kVertexShader);
  const unsigned fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  int ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) throw RunError("renderer: shader program failed to link");
  model_view_location_ = glGetUniformLocation(program_, "model_view");
  projection_location_ = glGetUniformLocation(program_, "projection");
  albedo_location_ = glGetUniformLocation(program_, "albedo");
  ambient_location_ = glGetUniformLocation(program_, "ambient");
  id_location_ = glGetUniformLocation(program_, "object_id");
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // meshes from the wild wind inconsistently
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
}

GlSceneDrawer::~GlSceneDrawer() {
  for (auto& [key, mesh] : meshes_) {
    glDeleteVertexArrays(1, &mesh.vao);
    glDeleteBuffers(1, &mesh.vertex_buffer);
    glDeleteBuffers(1, &mesh.index_buffer);
  }
  release_framebuffer();
  glDeleteProgram(program_);
}

const GlSceneDrawer::GpuMesh& GlSceneDrawer::upload(
    const std::shared_ptr<const TriangleMesh>& mesh) {
  auto it = meshes_.find(mesh.get());
  if (it != meshes_.end()) return it->second;
  GpuMesh gpu;
  gpu.source = mesh;
  std::vector<float> positions;
  positions.reserve(mesh->vertices.size() * 3);
  for (const auto& v : mesh->vertices) {
    positions.insert(positions.end(), {static_cast<float>(v.x()), static_cast<float>(v.y()),
                                       static_cast<float>(v.z())});
  }
  std::vector<unsigned> indices;
  indices.reserve(mesh->triangles.size() * 3);
  for (const auto& t : mesh->triangles) {
    indices.insert(indices.end(), {static_cast<unsigned>(t[0]), static_cast<unsigned>(t[1]),
                                   static_cast<unsigned>(t[2])});
  }
  glGenVertexArrays(1, &gpu.vao);
  glBindVertexArray(gpu.vao);
  glGenBuffers(1, &gpu.vertex_buffer);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.vertex_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positions.size() * sizeof(float)),
               positions.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glGenBuffers(1, &gpu.index_buffer);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.index_buffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned)),
               indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  gpu.index_count = static_cast<int>(indices.size());
  return meshes_.emplace(mesh.get(), std::move(gpu)).first->second;
}

void GlSceneDrawer::release_framebuffer() {
  if (framebuffer_ == 0) return;
  glDeleteFramebuffers(1, &framebuffer_);
  const unsigned targets[] = {depth_target_, color_target_, id_target_};
  glDeleteRenderbuffers(3, targets);
  glDeleteRenderbuffers(1, &z_buffer_);
  framebuffer_ = 0;
}

void GlSceneDrawer::ensure_framebuffer(int width, int height) {
  if (framebuffer_ != 0 && width == width_ && height == height_) return;
  release_framebuffer();
  width_ = width;
  height_ = height;
  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  auto attach = [&](unsigned* target, GLenum format, GLenum attachment) {
    glGenRenderbuffers(1, target);
    glBindRenderbuffer(GL_RENDERBUFFER, *target);
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, *target);
  };
  attach(&depth_target_, GL_R32F, GL_COLOR_ATTACHMENT0);
  attach(&color_target_, GL_RGBA8, GL_COLOR_ATTACHMENT1);
  attach(&id_target_, GL_R16UI, GL_COLOR_ATTACHMENT2);
  attach(&z_buffer_, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RunError("renderer: the off-screen framebuffer is incomplete");
}

Frame GlSceneDrawer::draw(const Scene& scene, const RenderRequest& request) {
  const CameraIntrinsics& intr = scene.intrinsics;
  ensure_framebuffer(intr.width, intr.height);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, intr.width, intr.height);
  // Only the images asked for are written: each attachment costs llvmpipe per fragment.
  const GLenum buffers[] = {request.depth ? GLenum{GL_COLOR_ATTACHMENT0} : GLenum{GL_NONE},
                            request.color ? GLenum{GL_COLOR_ATTACHMENT1} : GLenum{GL_NONE},
                            request.mask ? GLenum{GL_COLOR_ATTACHMENT2} : GLenum{GL_NONE}};
  glDrawBuffers(3, buffers);

  const Eigen::Isometry3d world_to_camera = scene.camera_pose.isometry().inverse();
  const bool with_table = scene.table.enabled && request.table;
  Eigen::Isometry3d table_pose = Eigen::Isometry3d::Identity();
  table_pose.linear() *= scene.table.half_size;
  const auto [near, far] = clip_range(scene, world_to_camera, with_table);
  const Eigen::Matrix4f projection = projection_from_intrinsics(intr, near, far);

  const float no_return[] = {0.f, 0.f, 0.f, 0.f};
  const float background[] = {kBackground.x(), kBackground.y(), kBackground.z(), 1.f};
  const unsigned no_object[] = {0, 0, 0, 0};
  const float farthest = 1.f;
  glClearBufferfv(GL_COLOR, 0, no_return);
  glClearBufferfv(GL_COLOR, 1, background);
  glClearBufferuiv(GL_COLOR, 2, no_object);
  glClearBufferfv(GL_DEPTH, 0, &farthest);

  glUseProgram(program_);
  glUniformMatrix4fv(projection_location_, 1, GL_FALSE, projection.data());
  glUniform1f(ambient_location_, kAmbient);
  auto draw_mesh = [&](const std::shared_ptr<const TriangleMesh>& mesh, const Eigen::Affine3d& pose,
                       const Eigen::Vector3f& albedo, unsigned id) {
    const GpuMesh& gpu = upload(mesh);
    const Eigen::Matrix4f model_view = (world_to_camera * pose).matrix().cast<float>();
    glUniformMatrix4fv(model_view_location_, 1, GL_FALSE, model_view.data());
    glUniform3fv(albedo_location_, 1, albedo.data());
    glUniform1ui(id_location_, id);
    glBindVertexArray(gpu.vao);
    glDrawElements(GL_TRIANGLES, gpu.index_count, GL_UNSIGNED_INT, nullptr);
  };
  if (with_table) draw_mesh(table_, Eigen::Affine3d(table_pose.matrix()), kTableAlbedo, 0);
  for (const auto& object : scene.objects) {
    draw_mesh(object.mesh, Eigen::Affine3d(object.pose.matrix()), object_albedo(object.id),
              object.id);
  }
  glBindVertexArray(0);

  // The projection puts image row 0 in window row 0, so read-back order is image order.
  Frame frame;
  auto read = [&](GLenum attachment, GLenum format, GLenum type, int cv_type) {
    cv::Mat image(intr.height, intr.width, cv_type);
    glReadBuffer(attachment);
    glReadPixels(0, 0, intr.width, intr.height, format, type, image.data);
    return image;
  };
  if (request.depth) frame.depth = read(GL_COLOR_ATTACHMENT0, GL_RED, GL_FLOAT, CV_32FC1);
  if (request.color) {
    const cv::Mat rgba = read(GL_COLOR_ATTACHMENT1, GL_RGBA, GL_UNSIGNED_BYTE, CV_8UC4);
    cv::cvtColor(rgba, frame.color, cv::COLOR_RGBA2BGR);
  }
  if (request.mask)
    frame.mask = read(GL_COLOR_ATTACHMENT2, GL_RED_INTEGER, GL_UNSIGNED_SHORT, CV_16UC1);
  return frame;
}

}  // namespace graspscope::render
