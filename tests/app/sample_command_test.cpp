// End-to-end: graspscope sample on a mesh and on a depth image, read back with numpy.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::run_graspscope;
using testing::ScratchDir;

TEST(SampleCommand, MeshInputWritesGraspsFiguresAndADataset) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.05, 0.04}), dir / "box.stl");
  const auto result = run_graspscope(
      "sample " + quoted(dir / "box.stl") + " --stable-pose 4 --grasps 20 --seed 3 --out " +
      quoted(dir / "out") + " --dataset " + quoted(dir / "ds") + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  EXPECT_EQ(summary["grasps"], 20);
  EXPECT_EQ(summary["collision_check"], "mesh");
  for (const char* name :
       {"grasps.json", "sampling.png", "crops.png", "depth.npy", "manifest.json"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / name)) << name;
  }
  const auto grasps = nlohmann::json::parse(testing::read_text(dir / "out/grasps.json"));
  EXPECT_EQ(grasps["schema"], "graspscope.grasps/1");
  EXPECT_EQ(grasps["diagnostics"]["accepted"], 20);
  ASSERT_EQ(grasps["grasps"].size(), 20u);
  const auto& g = grasps["grasps"][0];
  for (const char* key :
       {"id", "center", "angle", "depth", "width", "width_px", "contacts", "collision"}) {
    EXPECT_TRUE(g.contains(key)) << key;
  }
  // The dataset's hand poses are the grasps of grasps.json; its collision flags agree too.
  const auto check =
      testing::run_python(R"(
import sys, json, numpy as np
grasps = json.load(open(sys.argv[1]))["grasps"]
h = np.load(sys.argv[2] + "/tensors/hand_poses_00000.npz")["arr_0"]
d = np.load(sys.argv[2] + "/tensors/depth_ims_tf_table_00000.npz")["arr_0"]
cf = np.load(sys.argv[2] + "/tensors/collision_free_00000.npz")["arr_0"]
m = np.load(sys.argv[2] + "/tensors/obj_masks_00000.npz")["arr_0"]
assert h.shape == (20, 7) and d.shape == (20, 32, 32, 1) and m.dtype == np.uint8
for i, g in enumerate(grasps):
    assert abs(h[i, 0] - g["center"][1]) < 1e-3 and abs(h[i, 1] - g["center"][0]) < 1e-3
    assert abs(h[i, 2] - g["depth"]) < 1e-6 and abs(h[i, 6] - g["width_px"]) < 1e-3
    assert cf[i] == (0 if g["collision"] else 1)
assert set(np.unique(m)) <= {0, 255} and (m == 255).any()
assert abs(d[:, 15:17, 15:17, 0].min() - 0.65) < 2e-3  # the crop centres see the top of the box, standing 0.05 m tall
print("ok")
)",
                          quoted(dir / "out/grasps.json") + " " + quoted(dir / "ds"));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

TEST(SampleCommand, DepthImageInputUsesTheOccupancyCheck) {
  ScratchDir dir;
  // A 0.03 m wide, 0.04 m tall bar on a table 0.7 m below the camera.
  const auto make =
      testing::run_python(R"(
import sys, numpy as np
d = np.full((480, 640), 0.7, dtype=np.float32)
d[200:280, 300:335] = 0.66
d[0:5, :] = np.nan
np.save(sys.argv[1], d)
np.save(sys.argv[2], np.nan_to_num(d * 1000).astype(np.int32))
np.save(sys.argv[3], -d)
np.save(sys.argv[4], np.full((8, 8), 0.7, dtype=np.float32))
)",
                          quoted(dir / "depth.npy") + " " + quoted(dir / "wrong.npy") + " " +
                              quoted(dir / "negative.npy") + " " + quoted(dir / "tiny.npy"));
  ASSERT_EQ(make.exit_code, 0) << make.err;
  const auto result = run_graspscope("sample " + quoted(dir / "depth.npy") +
                                     " --grasps 10 --json --out " + quoted(dir / "out"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  EXPECT_EQ(summary["collision_check"], "occupancy");
  EXPECT_EQ(summary["grasps"], 10);
  // The five NaN rows are no returns; a clean step has no flying pixels.
  const std::string no_return =
      "3200 of 307200 pixels have no return: inpainted for edges, normals and crops; no contact "
      "or grasp depth comes from them";
  EXPECT_EQ(summary["warnings"], nlohmann::json::array({no_return}));
  // A sensor's mixed pixels: a column either side of the bar at the mean of its two depths.
  const auto mixed =
      testing::run_python(R"(
import sys, numpy as np
d = np.load(sys.argv[1])
d[200:280, 299] = d[200:280, 335] = 0.68
np.save(sys.argv[2], d)
)",
                          quoted(dir / "depth.npy") + " " + quoted(dir / "mixed.npy"));
  ASSERT_EQ(mixed.exit_code, 0) << mixed.err;
  const auto flying = run_graspscope("sample " + quoted(dir / "mixed.npy") +
                                     " --grasps 10 --json --out " + quoted(dir / "mixed"));
  ASSERT_EQ(flying.exit_code, 0) << flying.err;
  EXPECT_EQ(nlohmann::json::parse(flying.out)["warnings"],
            nlohmann::json::array({no_return,
                                   "160 flying pixels (depths between the two sides of a step) "
                                   "left out of the occupancy map that checks collisions"}));
  const auto bad =
      run_graspscope("sample " + quoted(dir / "wrong.npy") + " --out " + quoted(dir / "bad"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("expected a depth image of H x W, H x W x 1 or 1 x H x W"),
            std::string::npos)
      << bad.err;
  const auto size = run_graspscope("sample " + quoted(dir / "depth.npy") + " --width 320 --out " +
                                   quoted(dir / "bad"));
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_NE(size.err.find("the image is 640 x 480 pixels"), std::string::npos) << size.err;
  const auto negative =
      run_graspscope("sample " + quoted(dir / "negative.npy") + " --out " + quoted(dir / "bad"));
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("depths must be 0 or NaN (no return) or metres within"),
            std::string::npos)
      << negative.err;
  const auto tiny = run_graspscope(
      "sample " + quoted(dir / "tiny.npy") +
      " --width 8 --height 8 --cx 3.5 --cy 3.5 --downsample 16 --out " + quoted(dir / "bad"));
  EXPECT_EQ(tiny.exit_code, 2);
  EXPECT_NE(tiny.err.find("too small for --downsample"), std::string::npos) << tiny.err;
  fs::create_directories(dir / "busy");
  testing::write_text(dir / "busy/old.txt", "");
  const auto busy = run_graspscope("sample " + quoted(dir / "depth.npy") + " --dataset " +
                                   quoted(dir / "busy") + " --out " + quoted(dir / "bad"));
  EXPECT_EQ(busy.exit_code, 2);
  EXPECT_NE(busy.err.find("folder is not empty"), std::string::npos) << busy.err;
  EXPECT_FALSE(fs::exists(dir / "bad")) << "nothing may be written for bad input";
}

TEST(SampleCommand, NoGraspsSaysWhy) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.09, 0.09, 0.04}), dir / "wide.stl");
  const auto result =
      run_graspscope("sample " + quoted(dir / "wide.stl") + " --out " + quoted(dir / "out"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("0 grasps"), std::string::npos) << result.err;
  EXPECT_NE(
      result.err.find("(no grasps: no pair of edge points within the opening faces each other)"),
      std::string::npos)
      << result.err;
}

// A box cannot give 1000 grasps: the shortfall is a warning in grasps.json, in the --json summary
// and (without --json) on stderr, with the stage that ran dry.
TEST(SampleCommand, AShortfallIsAWarningOnStderrAndInGraspsJson) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.05, 0.04}), dir / "box.stl");
  const auto result = run_graspscope("sample " + quoted(dir / "box.stl") + " --grasps 1000 --out " +
                                     quoted(dir / "out") + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  const int got = summary["grasps"];
  ASSERT_LT(got, 1000);
  const auto grasps = nlohmann::json::parse(testing::read_text(dir / "out/grasps.json"));
  ASSERT_EQ(grasps["grasps"].size(), static_cast<std::size_t>(got));
  const std::string line = std::to_string(got) +
                           " of 1000 antipodal grasps asked; the sampler ran dry: the antipodal "
                           "pairs ran out";
  ASSERT_EQ(grasps["warnings"].size(), 1u) << grasps["warnings"];
  EXPECT_EQ(grasps["warnings"][0].get<std::string>().rfind(line, 0), 0u) << grasps["warnings"];
  EXPECT_EQ(summary["warnings"], grasps["warnings"]);
  // Without --json, on stderr.
  const auto plain = run_graspscope("sample " + quoted(dir / "box.stl") + " --grasps 1000 --out " +
                                    quoted(dir / "plain"));
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(plain.err.find("graspscope: warning: " + grasps["warnings"][0].get<std::string>()),
            std::string::npos)
      << plain.err;
  // As many as it can give: no warning.
  const auto enough = run_graspscope("sample " + quoted(dir / "box.stl") + " --grasps " +
                                     std::to_string(got) + " --out " + quoted(dir / "enough"));
  ASSERT_EQ(enough.exit_code, 0) << enough.err;
  EXPECT_EQ(enough.err.find("warning"), std::string::npos) << enough.err;
  EXPECT_EQ(nlohmann::json::parse(testing::read_text(dir / "enough/grasps.json"))["warnings"],
            nlohmann::json::array());
}

// The uniform sampler spreads grasps on and off the object; which lie on it is checked against
// the mask numpy reads, and every grasp's depth against the surface under its centre.
TEST(SampleCommand, UniformSamplerCoversTheImageOnAndOffTheObject) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.06, 0.08, 0.04}), dir / "box.stl");
  const auto result = run_graspscope("sample " + quoted(dir / "box.stl") +
                                     " --sampler uniform --uniform-step 16 --uniform-angles 2 "
                                     "--uniform-depth-offset 0.01 --gripper-width 0.07 --out " +
                                     quoted(dir / "out") + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_FALSE(fs::exists(dir / "out/sampling.png"));
  const auto check = testing::run_python(R"(
import json, sys, numpy as np
out = sys.argv[1]
g = json.load(open(out + "/grasps.json"))
mask = np.load(out + "/mask.npy"); depth = np.load(out + "/depth.npy")
c = np.array([q["center"] for q in g["grasps"]])
xs, ys = np.arange(45, 640 - 45, 16), np.arange(45, 480 - 45, 16)
assert len(c) == len(xs) * len(ys) * 2, len(c)
on = mask[c[:, 1].astype(int), c[:, 0].astype(int)] > 0
d = g["diagnostics"]
assert d["sampler"] == "uniform" and d["on_object"] == on.sum() and 0 < on.sum() < len(c), d
surface = depth[c[:, 1].astype(int), c[:, 0].astype(int)]
want = np.array([q["depth"] for q in g["grasps"]]) - 0.01
inner = np.array([abs(depth[int(y)-1:int(y)+2, int(x)-1:int(x)+2] - depth[int(y), int(x)]).max() < 1e-6 for x, y in c])
assert np.allclose(want[inner], surface[inner], atol=1e-6)
assert all(abs(q["width"] - 0.07) < 1e-12 for q in g["grasps"])
assert sorted({q["angle"] for q in g["grasps"]}) == [0.0, np.pi / 2]
print("ok")
)",
                                         quoted(dir / "out"));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

// A scene file keeps its own camera; a camera flag changes only its own key.
TEST(SampleCommand, SceneFilesKeepTheirCameraUnlessAFlagSaysOtherwise) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.05, 0.04}), dir / "box.stl");
  testing::write_text(dir / "scene.yaml",
                      "scene:\n  objects:\n    - {mesh: box.stl}\n"
                      "  camera: {image_width: 320, image_height: 240, cx: 159.5, cy: 119.5, "
                      "height: 0.5}\n");
  const auto kept = run_graspscope("sample " + quoted(dir / "scene.yaml") +
                                   " --grasps 5 --formats npy --out " + quoted(dir / "kept"));
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  const auto wider = run_graspscope("sample " + quoted(dir / "scene.yaml") +
                                    " --grasps 5 --formats npy --width 400 --cx 199.5 --out " +
                                    quoted(dir / "wider"));
  ASSERT_EQ(wider.exit_code, 0) << wider.err;
  const auto check = testing::run_python(R"(
import sys, json, numpy as np
for folder, shape in ((sys.argv[1], (240, 320)), (sys.argv[2], (240, 400))):
    assert np.load(folder + "/depth.npy").shape == shape, folder
    g = json.load(open(folder + "/grasps.json"))["camera"]
    assert abs(g["pose_camera_to_world"][2][3] - 0.5) < 1e-12, g
print("ok")
)",
                                         quoted(dir / "kept") + " " + quoted(dir / "wider"));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

// A depth image's unseen space (here a hole the camera returned nothing for) collides by
// default; on an image without holes the assumption changes nothing.
TEST(SampleCommand, UnseenSpaceOfADepthImageCollidesUnlessSaidFree) {
  ScratchDir dir;
  const auto make = testing::run_python(R"(
import sys, numpy as np
d = np.full((480, 640), 0.7, dtype=np.float32)
d[200:280, 300:335] = 0.66
np.save(sys.argv[1], d)
d[230:250, 250:300] = 0
np.save(sys.argv[2], d)
)",
                                        quoted(dir / "clean.npy") + " " + quoted(dir / "hole.npy"));
  ASSERT_EQ(make.exit_code, 0) << make.err;
  for (const std::string image : {"clean", "hole"}) {
    for (const std::string space : {"occupied", "free"}) {
      const auto r = run_graspscope("sample " + quoted(dir / (image + ".npy")) +
                                    " --grasps 50 --unknown-space " + space + " --json --out " +
                                    quoted(dir / (image + "_" + space)));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_EQ(nlohmann::json::parse(r.out)["unknown_space"], space);
    }
  }
  const auto check = testing::run_python(R"(
import sys, json
d = sys.argv[1]
def flags(name):
    g = json.load(open(d + "/" + name + "/grasps.json"))
    assert g["unknown_space"] == name.split("_")[1]
    return [(q["center"], q["angle"], q["collision"]) for q in g["grasps"]]
assert flags("clean_occupied") == [(c, a, f) for c, a, f in flags("clean_free")]
occ, free = flags("hole_occupied"), flags("hole_free")
assert [(c, a) for c, a, _ in occ] == [(c, a) for c, a, _ in free]
new = [c for (c, _, o), (_, _, f) in zip(occ, free) if o and not f]
assert all(o for (_, _, o), (_, _, f) in zip(occ, free) if f), "unseen space only adds collisions"
assert new, "a grasp over the hole collides"
# Each newly colliding grasp is near the hole (jaws up to 0.05 m / 2 + 0.02 m away: 35 px).
assert all(250 - 35 <= c[0] <= 300 + 35 and 230 - 35 <= c[1] <= 250 + 35 for c in new), new
print("ok")
)",
                                         quoted(dir.path()));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

// An image made to look like a real structured-light sensor's: H x W x 1 float32 as autolab_core
// saves it, shadows without a return beside the object's edges, speckle holes, and a distractor
// (the robot's own finger) outside the segmask. Every grasp's contacts lie on returns, within the
// gripper's opening in 3-D, and its centre on the mask.
TEST(SampleCommand, ARealSensorsImageWithHolesAndAMask) {
  ScratchDir dir;
  const auto make = testing::run_python(R"(
import sys, numpy as np
rng = np.random.default_rng(7)
d = np.full((480, 640), 0.7, dtype=np.float32)
d[200:280, 300:335] = 0.66                 # the object
d[200:280, 335:341] = 0                     # its shadow: the projector cannot see there
d[100:140, 450:470] = 0.6                   # a finger of the robot's gripper
d[rng.random(d.shape) < 0.05] = np.nan      # speckle
np.save(sys.argv[1], d[:, :, None])
m = np.zeros((480, 640), np.uint8); m[195:285, 295:345] = 255
np.save(sys.argv[2], m)
)",
                                        quoted(dir / "depth.npy") + " " + quoted(dir / "mask.npy"));
  ASSERT_EQ(make.exit_code, 0) << make.err;
  const auto r =
      run_graspscope("sample " + quoted(dir / "depth.npy") + " --mask " + quoted(dir / "mask.npy") +
                     " --grasps 30 --gripper-width 0.05 --json --out " + quoted(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_GT(summary["grasps"].get<int>(), 0) << r.out;
  EXPECT_EQ(summary["unknown_space"], "occupied");
  const auto check = testing::run_python(
      R"(
import sys, json, numpy as np
d = np.nan_to_num(np.load(sys.argv[1])[:, :, 0]); m = np.load(sys.argv[2])
g = json.load(open(sys.argv[3] + "/grasps.json"))
fx = fy = 525.0; cx, cy = 319.5, 239.5
def point(p):
    x, y = int(p[0]), int(p[1]); z = d[y, x]
    assert z > 0, ("a contact without a return", p)
    return np.array([(x - cx) * z / fx, (y - cy) * z / fy, z])
for q in g["grasps"]:
    c1, c2 = q["contacts"]
    assert np.linalg.norm(point(c1) - point(c2)) <= 0.05 + 1e-9, q
    x, y = np.round(q["center"]).astype(int)
    assert m[y, x] > 0, ("a grasp off the mask", q["center"])
    assert 0.6 < q["depth"] < 0.75, q["depth"]
assert g["diagnostics"]["pixels_without_return"] == int((d <= 0).sum())
print("ok")
)",
      quoted(dir / "depth.npy") + " " + quoted(dir / "mask.npy") + " " + quoted(dir / "out"));
  EXPECT_EQ(check.out, "ok\n") << check.err;
  const auto mesh_with_mask =
      run_graspscope("sample " + quoted(testing::source_dir() / "assets/meshes/box.obj") +
                     " --mask " + quoted(dir / "mask.npy") + " --out " + quoted(dir / "bad"));
  EXPECT_EQ(mesh_with_mask.exit_code, 2);
  EXPECT_NE(mesh_with_mask.err.find("--mask is for a depth image input"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

}  // namespace
}  // namespace graspscope
