#include "raycast_renderer.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "embree_device.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/heap_policy.hpp"
#include "scene_shading.hpp"

namespace graspscope::render {
namespace {

// rtcIntersect8 on 4 x 2 pixel tiles: measured fastest here (Debian's Embree has no native
// 16-wide packets on AVX2; 8 beat single rays 2.4x and 16 by 30 %).
constexpr int kTileWidth = 4, kTileHeight = 2, kLanes = kTileWidth * kTileHeight;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// A mesh's BVH and what refinement and shading need of it.
struct MeshBvh {
  std::shared_ptr<const TriangleMesh> source;  // keeps the cache key and the vertices alive
  RTCScene scene = nullptr;
  std::vector<Eigen::Vector3d> normals;  // unit, per triangle, mesh frame (zero if degenerate)
  Eigen::AlignedBox3d box;               // mesh frame

  explicit MeshBvh(std::shared_ptr<const TriangleMesh> mesh) : source(std::move(mesh)) {
    const TriangleMesh& m = *source;
    box = bounding_box(m);
    RTCDevice device = embree_device();
    scene = rtcNewScene(device);
    // Watertight traversal: rays through shared edges and vertices hit, as rasterisation
    // leaves no cracks between triangles.
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          m.vertices.size()));
    auto* i = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             m.triangles.size()));
    GS_CHECK(v != nullptr && i != nullptr, "Embree could not allocate the mesh buffers");
    for (std::size_t k = 0; k < m.vertices.size(); ++k)
      for (int c = 0; c < 3; ++c) v[3 * k + c] = static_cast<float>(m.vertices[k][c]);
    normals.reserve(m.triangles.size());
    for (std::size_t k = 0; k < m.triangles.size(); ++k) {
      const Eigen::Vector3i& t = m.triangles[k];
      for (int c = 0; c < 3; ++c) i[3 * k + c] = static_cast<unsigned>(t[c]);
      const Eigen::Vector3d n =
          (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
      const double norm = n.norm();
      normals.push_back(norm > 0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::Zero());
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
  }
  ~MeshBvh() { rtcReleaseScene(scene); }
  MeshBvh(const MeshBvh&) = delete;
  MeshBvh& operator=(const MeshBvh&) = delete;
};

// An object of the scene as the top-level BVH holds it: instance k is objects_[k].
struct Instance {
  const MeshBvh* bvh = nullptr;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // object -> world
  std::uint16_t id = 0;
  Eigen::Vector3f albedo = Eigen::Vector3f::Zero();

  bool operator==(const Instance& other) const {
    return bvh == other.bvh && pose.matrix() == other.pose.matrix() && id == other.id;
  }
};

std::uint8_t unorm8(float value) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.f, 1.f) * 255.f));
}

// BGR, as the OpenGL back ends read theirs back.
cv::Vec3b shade(const Eigen::Vector3f& albedo, double lambert) {
  const Eigen::Vector3f rgb = albedo * (kAmbient + (1.f - kAmbient) * static_cast<float>(lambert));
  return {unorm8(rgb.z()), unorm8(rgb.y()), unorm8(rgb.x())};
}

// The pixels whose rays may meet an object, tile-aligned: the image of the objects' bounding
// boxes, one pixel wider all round; the whole image when a box reaches behind the camera.
cv::Rect objects_region(const std::vector<Instance>& instances, const Scene& scene) {
  const CameraIntrinsics& k = scene.intrinsics;
  const cv::Rect image(0, 0, k.width, k.height);
  const Eigen::Isometry3d world_to_camera = scene.camera_pose.isometry().inverse();
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const Instance& instance : instances) {
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p =
          world_to_camera *
          (instance.pose * instance.bvh->box.corner(Eigen::AlignedBox3d::CornerType(corner)));
      if (p.z() <= 1e-9) return image;
      const Eigen::Vector2d pixel = k.project(p);
      x0 = std::min(x0, pixel.x());
      x1 = std::max(x1, pixel.x());
      y0 = std::min(y0, pixel.y());
      y1 = std::max(y1, pixel.y());
    }
  }
  if (instances.empty() || !(x1 >= -1 && y1 >= -1 && x0 <= k.width && y0 <= k.height)) return {};
  const int left = std::max(0, static_cast<int>(std::floor(x0)) - 1) / kTileWidth * kTileWidth;
  const int top = std::max(0, static_cast<int>(std::floor(y0)) - 1) / kTileHeight * kTileHeight;
  const int right = std::min(k.width, static_cast<int>(std::ceil(x1)) + 2);
  const int bottom = std::min(k.height, static_cast<int>(std::ceil(y1)) + 2);
  return cv::Rect(left, top, std::max(0, right - left), std::max(0, bottom - top)) & image;
}

class RayCastRenderer final : public Renderer {
 public:
  RayCastRenderer() {
    // As the OpenGL back ends do: each frame's megabyte buffers stay in the heap instead of
    // being faulted in afresh.
    keep_large_buffers_in_heap();
  }

  ~RayCastRenderer() override {
    if (top_ != nullptr) rtcReleaseScene(top_);
  }

  Frame render(const Scene& scene, const RenderRequest& request) override {
    place(scene);
    const CameraIntrinsics& k = scene.intrinsics;
    Frame frame;
    const cv::Vec3b background(unorm8(kBackground.z()), unorm8(kBackground.y()),
                               unorm8(kBackground.x()));
    // What a pixel that meets nothing holds; rays overwrite the rest.
    if (request.depth) frame.depth = cv::Mat::zeros(k.height, k.width, CV_32FC1);
    if (request.color) frame.color = cv::Mat(k.height, k.width, CV_8UC3, background);
    if (request.mask) frame.mask = cv::Mat::zeros(k.height, k.width, CV_16UC1);
    const bool with_table = scene.table.enabled && request.table;
    const Eigen::Matrix3d rotation = scene.camera_pose.rotation;  // camera -> world
    const Eigen::Vector3d eye = scene.camera_pose.translation;
    // The ray through pixel (x, y) in the world frame, scaled to unit camera z (t is the
    // depth), and where it meets the table (infinity where it does not).
    auto ray = [&](int x, int y) {
      const double ray_y = (y - k.cy) / k.fy;
      const double ray_x = (x - k.cx - k.skew * ray_y) / k.fx;
      return Eigen::Vector3d(rotation * Eigen::Vector3d(ray_x, ray_y, 1.0));
    };
    auto table_hit = [&](const Eigen::Vector3d& d) {
      if (with_table && d.z() != 0) {
        const double t = -eye.z() / d.z();
        const Eigen::Vector3d p = eye + t * d;
        const double s = scene.table.half_size;
        if (t > 0 && std::abs(p.x()) <= s && std::abs(p.y()) <= s) return t;
      }
      return std::numeric_limits<double>::infinity();
    };
    auto write = [&](int x, int y, double depth, std::uint16_t id, const Eigen::Vector3f& albedo,
                     double lambert) {
      if (request.depth) frame.depth.at<float>(y, x) = static_cast<float>(depth);
      if (request.mask) frame.mask.at<std::uint16_t>(y, x) = id;
      if (request.color) frame.color.at<cv::Vec3b>(y, x) = shade(albedo, lambert);
    };

    // The table, exactly, at every pixel; then the objects over it, by rays through the BVH in
    // the image of their boxes only.
    if (with_table) {
      // Along a row the ray moves by a constant step, so each pixel costs one division.
      const Eigen::Vector3d step = rotation.col(0) / k.fx;
      tbb::parallel_for(
          tbb::blocked_range<int>(0, k.height), [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y < rows.end(); ++y) {
              const Eigen::Vector3d start = ray(0, y);
              float* depth_row = request.depth ? frame.depth.ptr<float>(y) : nullptr;
              cv::Vec3b* color_row = request.color ? frame.color.ptr<cv::Vec3b>(y) : nullptr;
              for (int x = 0; x < k.width; ++x) {
                const Eigen::Vector3d d = start + x * step;
                const double t = table_hit(d);
                if (std::isinf(t)) continue;
                if (depth_row) depth_row[x] = static_cast<float>(t);
                if (color_row) color_row[x] = shade(kTableAlbedo, std::abs(d.z()) / d.norm());
              }
            }
          });
    }
    const cv::Rect objects = objects_region(instances_, scene);
    const int tile_rows = (objects.height + kTileHeight - 1) / kTileHeight;
    const int tile_columns = (objects.width + kTileWidth - 1) / kTileWidth;
    auto trace_tile = [&](int tile_row, int tile_column) {
      alignas(32) RTCRayHit8 query;
      alignas(32) int valid[kLanes];
      Eigen::Vector3d direction[kLanes];
      const int tile_x = objects.x + tile_column * kTileWidth;
      const int tile_y = objects.y + tile_row * kTileHeight;
      for (int lane = 0; lane < kLanes; ++lane) {
        const int x = tile_x + lane % kTileWidth;
        const int y = tile_y + lane / kTileWidth;
        valid[lane] = x < objects.x + objects.width && y < objects.y + objects.height ? -1 : 0;
        const Eigen::Vector3d d = ray(x, y);
        direction[lane] = d;
        const double table_t = table_hit(d);  // the table hides what is below it
        query.ray.org_x[lane] = static_cast<float>(eye.x());
        query.ray.org_y[lane] = static_cast<float>(eye.y());
        query.ray.org_z[lane] = static_cast<float>(eye.z());
        query.ray.dir_x[lane] = static_cast<float>(d.x());
        query.ray.dir_y[lane] = static_cast<float>(d.y());
        query.ray.dir_z[lane] = static_cast<float>(d.z());
        query.ray.tnear[lane] = 0.f;
        query.ray.time[lane] = 0.f;
        query.ray.tfar[lane] = std::isinf(table_t) ? kInfinity : static_cast<float>(table_t);
        query.ray.mask[lane] = std::numeric_limits<unsigned>::max();
        query.ray.id[lane] = static_cast<unsigned>(lane);
        query.ray.flags[lane] = 0;
        query.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
        query.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
      }
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect8(valid, top_, &context, &query);
      for (int lane = 0; lane < kLanes; ++lane) {
        if (valid[lane] == 0 || query.hit.instID[0][lane] == RTC_INVALID_GEOMETRY_ID) continue;
        const Eigen::Vector3d& d = direction[lane];
        const Instance& instance = instances_[query.hit.instID[0][lane]];
        const unsigned triangle = query.hit.primID[lane];
        const TriangleMesh& mesh = *instance.bvh->source;
        // The triangle's plane in double precision: the float hit distance is exact to about
        // 1e-7 of the range; the plane's is to rounding.
        const Eigen::Vector3d n = instance.pose.linear() * instance.bvh->normals[triangle];
        const Eigen::Vector3d a = instance.pose * mesh.vertices[mesh.triangles[triangle][0]];
        const double along = n.dot(d);
        double depth = query.ray.tfar[lane];
        if (along != 0) {
          const double t = n.dot(a - eye) / along;
          if (t > 0) depth = t;
        }
        write(tile_x + lane % kTileWidth, tile_y + lane / kTileWidth, depth, instance.id,
              instance.albedo, std::abs(along) / d.norm());
      }
    };
    tbb::parallel_for(tbb::blocked_range<int>(0, tile_rows),
                      [&](const tbb::blocked_range<int>& rows) {
                        for (int row = rows.begin(); row < rows.end(); ++row)
                          for (int column = 0; column < tile_columns; ++column)
                            trace_tile(row, column);
                      });
    return frame;
  }

  std::string description() const override {
    const std::size_t threads =
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    return std::string("ray cast (Embree ") + RTC_VERSION_STRING + ", " + std::to_string(threads) +
           (threads == 1 ? " thread)" : " threads)");
  }

 private:
  const MeshBvh& bvh(const std::shared_ptr<const TriangleMesh>& mesh) {
    auto it = meshes_.find(mesh.get());
    if (it == meshes_.end())
      it = meshes_.emplace(mesh.get(), std::make_unique<MeshBvh>(mesh)).first;
    return *it->second;
  }

  // The top-level BVH of the scene's objects, rebuilt only when an object or a pose changes
  // (views of one scene reuse it).
  void place(const Scene& scene) {
    std::vector<Instance> wanted;
    for (const SceneObject& object : scene.objects) {
      if (object.mesh->triangles.empty()) continue;
      wanted.push_back({&bvh(object.mesh), object.pose, object.id, object_albedo(object.id)});
    }
    if (top_ != nullptr && wanted == instances_) return;
    if (top_ != nullptr) rtcReleaseScene(top_);
    instances_ = std::move(wanted);
    RTCDevice device = embree_device();
    top_ = rtcNewScene(device);
    for (std::size_t k = 0; k < instances_.size(); ++k) {
      RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(geometry, instances_[k].bvh->scene);
      const Eigen::Matrix<float, 3, 4> transform =
          instances_[k].pose.matrix().topRows<3>().cast<float>();  // column-major
      rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, transform.data());
      rtcCommitGeometry(geometry);
      rtcAttachGeometryByID(top_, geometry, static_cast<unsigned>(k));
      rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(top_);
  }

  std::unordered_map<const TriangleMesh*, std::unique_ptr<MeshBvh>> meshes_;
  std::vector<Instance> instances_;
  RTCScene top_ = nullptr;
};

}  // namespace

std::unique_ptr<Renderer> make_raycast_renderer() { return std::make_unique<RayCastRenderer>(); }

}  // namespace graspscope::render
