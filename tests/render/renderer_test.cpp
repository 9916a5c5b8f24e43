#include "graspscope/render/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "graspscope/core/error.hpp"
#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"

namespace graspscope::render {
namespace {

// One renderer (one GL context) per back end for the whole suite; every back end this build holds
// is tested, and one that was built must work here. Never destroyed: Mesa's and LLVM's own exit
// handlers, registered when a module loads, run before those of an object made earlier.
Renderer& renderer(RenderBackend backend) {
  static std::map<RenderBackend, Renderer*> instances;
  Renderer*& instance = instances[backend];
  if (instance == nullptr) instance = make_renderer(backend).release();
  return *instance;
}

bool built(RenderBackend backend) {
  const auto all = built_render_backends();
  return std::find(all.begin(), all.end(), backend) != all.end();
}

SceneObject object(TriangleMesh mesh, const Eigen::Vector3d& position, std::uint16_t id) {
  SceneObject o;
  o.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
  o.pose.translation() = position;
  o.id = id;
  return o;
}

// The pixels of one object id: how many, and their centroid (x, y).
struct Blob {
  int count = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};

Blob mask_blob(const cv::Mat& mask, std::uint16_t id) {
  Blob blob;
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      if (mask.at<std::uint16_t>(r, c) != id) continue;
      blob.centroid += Eigen::Vector2d(c, r);
      ++blob.count;
    }
  }
  if (blob.count > 0) blob.centroid /= blob.count;
  return blob;
}

Scene top_down_scene(double height) {
  Scene scene;
  scene.intrinsics = primesense_intrinsics();
  scene.camera_pose = top_down_camera(height);
  return scene;
}

class RendererTest : public ::testing::TestWithParam<RenderBackend> {
 protected:
  Renderer& renderer() { return graspscope::render::renderer(GetParam()); }
};

TEST_P(RendererTest, DescribesItsBackEnd) {
  const std::map<RenderBackend, std::string> prefix = {{RenderBackend::kOsMesa, "OSMesa, "},
                                                       {RenderBackend::kEgl, "EGL, "},
                                                       {RenderBackend::kRayCast, "ray cast ("}};
  EXPECT_EQ(renderer().description().rfind(prefix.at(GetParam()), 0), 0u)
      << renderer().description();
}

TEST_P(RendererTest, TablePlaneIsExactAtEveryPixel) {
  const Frame frame = renderer().render(top_down_scene(0.7));
  ASSERT_EQ(frame.depth.type(), CV_32FC1);
  ASSERT_EQ(frame.depth.rows, 480);
  ASSERT_EQ(frame.depth.cols, 640);
  double worst = 0;
  for (int r = 0; r < frame.depth.rows; ++r) {
    for (int c = 0; c < frame.depth.cols; ++c)
      worst = std::max(worst, std::abs(frame.depth.at<float>(r, c) - 0.7));
  }
  EXPECT_LT(worst, 0.5e-3);
  EXPECT_LT(worst, 1e-6) << "depth is camera-frame z, not a z-buffer's";
}

TEST_P(RendererTest, TiltedPlaneMatchesRayIntersection) {
  Scene scene = top_down_scene(0.7);
  scene.camera_pose = look_at({0.25, -0.3, 0.55}, {0.02, 0.03, 0.0});
  const Frame frame = renderer().render(scene);
  const CameraIntrinsics& k = scene.intrinsics;
  const Eigen::Matrix3d R = scene.camera_pose.rotation;
  const Eigen::Vector3d eye = scene.camera_pose.translation;
  double worst = 0;
  int hits = 0;
  for (int r = 0; r < k.height; ++r) {
    for (int c = 0; c < k.width; ++c) {
      // The ray through pixel (c, r) with unit camera z meets z_world = 0 at depth t.
      const Eigen::Vector3d ray = k.deproject(Eigen::Vector2d(c, r), 1.0);
      const double t = -eye.z() / (R * ray).z();
      const float d = frame.depth.at<float>(r, c);
      if (d > 0) {
        ++hits;
        worst = std::max(worst, std::abs(d - t));
      }
    }
  }
  EXPECT_EQ(hits, k.width * k.height);
  EXPECT_LT(worst, 0.5e-3);
}

TEST_P(RendererTest, BoxTopDepthAndFootprint) {
  Scene scene = top_down_scene(0.7);
  const Eigen::Vector3d size(0.06, 0.04, 0.05);
  scene.objects.push_back(object(make_box(size), {0.03, -0.02, size.z() / 2}, 3));
  const Frame frame = renderer().render(scene);
  const CameraIntrinsics& k = scene.intrinsics;
  const Eigen::Isometry3d world_to_camera = scene.camera_pose.isometry().inverse();
  // The top face at height 0.05 lies at depth 0.65; its corners project through K.
  const Eigen::Vector3d corner_a = world_to_camera * Eigen::Vector3d(0.0, -0.04, 0.05);
  const Eigen::Vector3d corner_b = world_to_camera * Eigen::Vector3d(0.06, 0.0, 0.05);
  const Eigen::Vector2d pa = k.project(corner_a), pb = k.project(corner_b);
  const double x0 = std::min(pa.x(), pb.x()), x1 = std::max(pa.x(), pb.x());
  const double y0 = std::min(pa.y(), pb.y()), y1 = std::max(pa.y(), pb.y());
  int inside = 0;
  for (int r = 0; r < k.height; ++r) {
    for (int c = 0; c < k.width; ++c) {
      const bool in_top = c > x0 + 0.5 && c < x1 - 0.5 && r > y0 + 0.5 && r < y1 - 0.5;
      const bool outside_box = c < x0 - 0.5 || c > x1 + 0.5 || r < y0 - 0.5 || r > y1 + 0.5;
      const float d = frame.depth.at<float>(r, c);
      const auto id = frame.mask.at<std::uint16_t>(r, c);
      if (in_top) {
        ++inside;
        EXPECT_NEAR(d, 0.65, 0.5e-3) << r << "," << c;
        EXPECT_EQ(id, 3);
      }
      // The top is the nearest face, so nothing of the box shows beyond its top's outline.
      if (outside_box) {
        EXPECT_EQ(id, 0);
        EXPECT_NEAR(d, 0.7, 0.5e-3);
      }
    }
  }
  EXPECT_GT(inside, 1400);  // about 47 x 31 pixels
}

TEST_P(RendererTest, PointsLandOnThePixelsKPredicts) {
  // A thin square plate parallel to the image plane: its image is a square whose pixel centroid
  // is the projection of the plate's centre.
  Scene scene = top_down_scene(0.7);
  scene.table.enabled = false;
  const Eigen::Vector3d centre(0.0731, 0.0412, 0.1);
  scene.objects.push_back(object(make_box({0.02, 0.02, 0.001}), centre, 1));
  const Blob blob = mask_blob(renderer().render(scene).mask, 1);
  ASSERT_GT(blob.count, 100);
  const Eigen::Vector3d top_centre =
      scene.camera_pose.isometry().inverse() * (centre + Eigen::Vector3d(0, 0, 0.0005));
  const Eigen::Vector2d expected = scene.intrinsics.project(top_centre);
  EXPECT_LT((blob.centroid - expected).norm(), 0.5);
  // And the projection agrees with the analytic pinhole for this camera.
  EXPECT_NEAR(expected.x(), 319.5 + 525 * 0.0731 / 0.5995, 1e-9);
}

TEST_P(RendererTest, SkewedAndOffCentreIntrinsics) {
  Scene scene = top_down_scene(0.6);
  scene.table.enabled = false;
  scene.intrinsics.width = 320;
  scene.intrinsics.height = 240;
  scene.intrinsics.fx = 300;
  scene.intrinsics.fy = 280;
  scene.intrinsics.cx = 150.25;
  scene.intrinsics.cy = 130.75;
  scene.intrinsics.skew = 20;
  const Eigen::Vector3d centre(-0.03, 0.02, 0.05);
  scene.objects.push_back(object(make_box({0.02, 0.02, 0.001}), centre, 1));
  // The image of the square is a parallelogram (skew); its centroid is still the centre's image.
  const Blob blob = mask_blob(renderer().render(scene).mask, 1);
  ASSERT_GT(blob.count, 50);
  const Eigen::Vector2d expected = scene.intrinsics.project(
      scene.camera_pose.isometry().inverse() * (centre + Eigen::Vector3d(0, 0, 0.0005)));
  EXPECT_LT((blob.centroid - expected).norm(), 0.5);
}

TEST_P(RendererTest, WithoutTableBackgroundHasNoReturn) {
  Scene scene = top_down_scene(0.7);
  scene.objects.push_back(object(make_sphere(0.03, 3), {0, 0, 0.03}, 1));
  RenderRequest request;
  request.table = false;
  const Frame frame = renderer().render(scene, request);
  EXPECT_EQ(frame.depth.at<float>(0, 0), 0.0f);
  EXPECT_EQ(frame.mask.at<std::uint16_t>(0, 0), 0);
  EXPECT_NEAR(frame.depth.at<float>(239, 319), 0.7 - 0.06, 1e-3);  // near the sphere's top
  // The colour image shows the object brighter than the empty background.
  const cv::Vec3b centre = frame.color.at<cv::Vec3b>(240, 320),
                  corner = frame.color.at<cv::Vec3b>(0, 0);
  EXPECT_GT(centre[0] + centre[1] + centre[2], corner[0] + corner[1] + corner[2] + 100);
}

TEST_P(RendererTest, NearerObjectsOccludeAndKeepTheirIds) {
  Scene scene = top_down_scene(0.7);
  scene.objects.push_back(object(make_box({0.1, 0.1, 0.02}), {0, 0, 0.01}, 1));
  scene.objects.push_back(object(make_box({0.02, 0.02, 0.02}), {0, 0, 0.03}, 2));
  const Frame frame = renderer().render(scene);
  EXPECT_EQ(frame.mask.at<std::uint16_t>(240, 320), 2);
  EXPECT_NEAR(frame.depth.at<float>(240, 320), 0.66, 0.5e-3);
  EXPECT_EQ(frame.mask.at<std::uint16_t>(240, 350), 1);  // 0.039 m off centre, on the wide box
  EXPECT_NEAR(frame.depth.at<float>(240, 350), 0.68, 0.5e-3);
}

TEST_P(RendererTest, RequestLeavesOutWhatIsNotAskedFor) {
  RenderRequest depth_only;
  depth_only.color = false;
  depth_only.mask = false;
  const Frame frame = renderer().render(top_down_scene(0.7), depth_only);
  EXPECT_FALSE(frame.depth.empty());
  EXPECT_TRUE(frame.color.empty());
  EXPECT_TRUE(frame.mask.empty());
}

TEST_P(RendererTest, MovedObjectIsDrawnWhereItNowIs) {
  // The same mesh in a second place: back ends that keep a mesh's buffers or BVH between frames
  // must still follow its pose.
  // A thin plate parallel to the image: its image moves as its centre's projection does.
  Scene scene = top_down_scene(0.7);
  scene.objects.push_back(object(make_box({0.02, 0.02, 0.001}), {0.05, 0, 0.1}, 1));
  const Blob first = mask_blob(renderer().render(scene).mask, 1);
  scene.objects[0].pose.translation() = Eigen::Vector3d(-0.05, 0.03, 0.1);
  const Blob second = mask_blob(renderer().render(scene).mask, 1);
  ASSERT_GT(first.count, 300);
  EXPECT_NEAR(first.count, second.count, 0.05 * first.count);
  const Eigen::Vector2d shift = second.centroid - first.centroid;
  EXPECT_NEAR(shift.x(), -0.1 * 525 / 0.5995, 0.5);   // 0.1 m to world -x, the top 0.5995 m away
  EXPECT_NEAR(shift.y(), -0.03 * 525 / 0.5995, 0.5);  // world +y is image -y
}

std::string backend_label(const ::testing::TestParamInfo<RenderBackend>& info) {
  return render_backend_name(info.param);
}

INSTANTIATE_TEST_SUITE_P(Builtin, RendererTest, ::testing::ValuesIn(built_render_backends()),
                         backend_label);

// The scenes the back ends are compared on: a real mesh on the table from above, two primitives
// seen obliquely, a cylinder alone through skewed, off-centre intrinsics, and objects cut by the
// image border and reaching behind the camera.
std::vector<Scene> comparison_scenes() {
  std::vector<Scene> scenes;
  Scene mug = top_down_scene(0.5);
  const LoadedMesh loaded =
      load_mesh(std::string(GRASPSCOPE_SOURCE_DIR) + "/assets/meshes/mug.obj");
  SceneObject mug_object = object(loaded.mesh, {0.01, -0.02, 0}, 1);
  mug_object.pose.translation().z() = -bounding_box(loaded.mesh).min().z();
  mug.objects.push_back(mug_object);
  scenes.push_back(mug);

  Scene oblique = top_down_scene(0.7);
  oblique.camera_pose = look_at({0.3, -0.25, 0.45}, {0.0, 0.0, 0.03});
  oblique.objects.push_back(object(make_sphere(0.04, 4), {0.02, 0.03, 0.04}, 1));
  SceneObject box = object(make_box({0.06, 0.03, 0.05}), {-0.04, -0.02, 0.025}, 2);
  box.pose.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  oblique.objects.push_back(box);
  scenes.push_back(oblique);

  Scene skewed = top_down_scene(0.6);
  skewed.table.enabled = false;
  skewed.intrinsics.width = 320;
  skewed.intrinsics.height = 240;
  skewed.intrinsics.fx = 300;
  skewed.intrinsics.fy = 280;
  skewed.intrinsics.cx = 150.25;
  skewed.intrinsics.cy = 130.75;
  skewed.intrinsics.skew = 20;
  SceneObject cylinder = object(make_cylinder(0.03, 0.08, 48), {0.01, 0.0, 0.04}, 3);
  cylinder.pose.rotate(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 1, 0).normalized()));
  skewed.objects.push_back(cylinder);
  scenes.push_back(skewed);

  // No table, a box cut by the image's right border, and a pole that reaches up past the camera
  // (so that behind it, too).
  Scene edges = top_down_scene(0.3);
  edges.table.enabled = false;
  edges.objects.push_back(object(make_box({0.1, 0.1, 0.02}), {0.17, 0.0, 0.01}, 1));
  edges.objects.push_back(object(make_cylinder(0.01, 0.5, 32), {-0.08, 0.05, 0.25}, 2));
  scenes.push_back(edges);
  return scenes;
}

// How two frames of one scene agree: everywhere for the masks, and away from silhouettes for depth
// and colour (a pixel whose 3 x 3 neighbourhood has one id and returns in both frames, and no
// depth step over 1 cm in the first: occluding edges within an object count as silhouettes).
struct Agreement {
  int pixels = 0, object_pixels = 0, mask_differs = 0;
  int interior = 0;  // pixels compared for depth and colour
  double worst_depth = 0;
  int color_differs = 0;  // interior pixels more than 2 levels apart in some channel
};

Agreement compare(const Frame& a, const Frame& b) {
  Agreement out;
  const int rows = a.depth.rows, cols = a.depth.cols;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      ++out.pixels;
      const auto id = a.mask.at<std::uint16_t>(r, c);
      out.object_pixels += id != 0;
      out.mask_differs += id != b.mask.at<std::uint16_t>(r, c);
      if (r == 0 || c == 0 || r == rows - 1 || c == cols - 1) continue;
      bool interior = true;
      float lo = a.depth.at<float>(r, c), hi = lo;
      for (int dr = -1; dr <= 1 && interior; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const float da = a.depth.at<float>(r + dr, c + dc);
          lo = std::min(lo, da);
          hi = std::max(hi, da);
          interior = interior && a.mask.at<std::uint16_t>(r + dr, c + dc) == id &&
                     b.mask.at<std::uint16_t>(r + dr, c + dc) == id && da > 0 &&
                     b.depth.at<float>(r + dr, c + dc) > 0;
        }
      }
      if (!interior || hi - lo > 0.01f) continue;
      ++out.interior;
      out.worst_depth = std::max(
          out.worst_depth, double(std::abs(a.depth.at<float>(r, c) - b.depth.at<float>(r, c))));
      int worst_color = 0;
      for (int k = 0; k < 3; ++k) {
        worst_color = std::max(
            worst_color, std::abs(a.color.at<cv::Vec3b>(r, c)[k] - b.color.at<cv::Vec3b>(r, c)[k]));
      }
      out.color_differs += worst_color > 2;
    }
  }
  return out;
}

// The OpenGL back end the others are checked against: OSMesa, the oldest, else EGL.
std::optional<RenderBackend> reference_backend() {
  if (built(RenderBackend::kOsMesa)) return RenderBackend::kOsMesa;
  if (built(RenderBackend::kEgl)) return RenderBackend::kEgl;
  return std::nullopt;
}

TEST(RendererBackends, EglDepthEqualsOsMesa) {
  if (!built(RenderBackend::kEgl) || !built(RenderBackend::kOsMesa))
    GTEST_SKIP() << "this build lacks the EGL or the OSMesa back end";
  for (const Scene& scene : comparison_scenes()) {
    const Frame osmesa = renderer(RenderBackend::kOsMesa).render(scene);
    const Frame egl = renderer(RenderBackend::kEgl).render(scene);
    const Agreement a = compare(osmesa, egl);
    EXPECT_GT(a.interior, 500);
    EXPECT_LT(a.worst_depth, 1e-6);
    EXPECT_EQ(a.color_differs, 0);
    EXPECT_LE(a.mask_differs, a.object_pixels / 1000);  // GPUs rasterise edges their own way
  }
}

TEST(RendererBackends, RayCastDepthEqualsOpenGlAwayFromSilhouettes) {
  const auto reference = reference_backend();
  if (!reference) GTEST_SKIP() << "this build has no OpenGL back end to compare with";
  for (const Scene& scene : comparison_scenes()) {
    const Frame gl = renderer(*reference).render(scene);
    const Frame rays = renderer(RenderBackend::kRayCast).render(scene);
    const Agreement a = compare(gl, rays);
    EXPECT_GT(a.interior, 500);
    EXPECT_LT(a.worst_depth, 1e-4);  // 0.1 mm
    // The same Lambert shading, each rounded once; pixels on a crease between two faces may see
    // either face.
    EXPECT_LE(a.color_differs, a.interior / 200);
    // Rays through pixel centres see what the rasteriser covers, but for pixels on edges.
    EXPECT_LT(a.mask_differs, a.object_pixels / 100);
  }
}

TEST(RendererBackends, InterleavedContextsEachDrawTheirOwnScene) {
  // OSMesa and EGL share Mesa's dispatch in one process: each must make its context current
  // before drawing, or its frame comes from the other's context.
  if (!built(RenderBackend::kEgl) || !built(RenderBackend::kOsMesa))
    GTEST_SKIP() << "this build lacks the EGL or the OSMesa back end";
  const std::vector<Scene> scenes = comparison_scenes();
  Renderer& osmesa = renderer(RenderBackend::kOsMesa);
  Renderer& egl = renderer(RenderBackend::kEgl);
  const Frame a1 = osmesa.render(scenes[0]);
  const Frame b1 = egl.render(scenes[2]);
  const Frame a2 = osmesa.render(scenes[0]);
  const Frame b2 = egl.render(scenes[2]);
  ASSERT_EQ(a2.depth.size(), a1.depth.size());
  ASSERT_EQ(b2.depth.size(), b1.depth.size());
  EXPECT_EQ(cv::norm(a1.depth, a2.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(b1.depth, b2.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(b1.depth.cols, 320);
}

TEST(RendererBackends, AutoIsEglWhereEglWorks) {
  const std::string automatic = make_renderer(RenderBackend::kAuto)->description();
  const std::string expected = built(RenderBackend::kEgl)      ? "EGL, "
                               : built(RenderBackend::kOsMesa) ? "OSMesa, "
                                                               : "ray cast (";
  EXPECT_EQ(automatic.rfind(expected, 0), 0u) << automatic;
}

TEST(RendererBackends, NamesRoundTripAndUnknownOnesAreErrors) {
  for (const std::string& name : render_backend_names())
    EXPECT_EQ(render_backend_name(parse_render_backend(name, "test")), name);
  try {
    parse_render_backend("vulkan", "scene.camera.backend");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "scene.camera.backend: unknown renderer back end 'vulkan'; expected auto, osmesa, "
              "egl or raycast");
  }
}

}  // namespace
}  // namespace graspscope::render
