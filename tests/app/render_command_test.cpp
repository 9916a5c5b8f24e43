// End-to-end: the graspscope executable, its files, and numpy / Python reading them.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>

#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::run_graspscope;
using testing::run_python;
using testing::ScratchDir;

TEST(RenderCommand, DefaultsWriteEveryFileAndNumpyReadsThem) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.045, 0.06}), dir / "box.obj");
  const auto result =
      run_graspscope("render " + quoted(dir / "box.obj") + " --out " + quoted(dir / "out"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1)
      << "one summary line: " << result.err;
  for (const char* name :
       {"depth.npy", "depth.png", "color.png", "mask.npy", "mask.png", "camera.intr", "camera.tf",
        "cloud.pcd", "occupancy.bt", "scene.json", "manifest.json"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / name)) << name;
  }
  // The most probable pose of the box lies on a 0.045 x 0.06 face: 0.03 tall, so its top is at
  // 0.67 m; the table at 0.7 m; the box footprint is 0.045 x 0.06 m.
  const auto check = run_python(R"(
import sys, json, numpy as np
out = sys.argv[1]
d = np.load(out + "/depth.npy"); m = np.load(out + "/mask.npy")
assert d.dtype == np.float32 and d.shape == (480, 640), (d.dtype, d.shape)
assert m.dtype == np.uint16 and m.shape == (480, 640)
assert abs(d[0, 0] - 0.7) < 5e-4 and abs(d[240, 320] - 0.67) < 5e-4, (d[0, 0], d[240, 320])
area_m2 = (m == 1).sum() * (0.67 / 525.0) ** 2
assert abs(area_m2 - 0.045 * 0.06) < 0.06 * 0.045 * 0.06, area_m2
k = json.load(open(out + "/camera.intr"))
assert (k["_fx"], k["_cx"], k["_cy"], k["_width"], k["_height"]) == (525.0, 319.5, 239.5, 640, 480)
lines = open(out + "/camera.tf").read().split("\n")
assert lines[0] == "camera" and lines[1] == "world" and lines[2].split() == ["0.000000000", "0.000000000", "0.700000000"], lines
# cloud.pcd (binary) equals the deprojection of depth.npy, moved to the world frame.
raw = open(out + "/cloud.pcd", "rb").read()
head, body = raw.split(b"DATA binary\n", 1)
fields = {l.split()[0]: l.split()[1:] for l in head.split(b"\n") if l}
assert fields[b"FIELDS"][:3] == [b"x", b"y", b"z"], fields
n = int(fields[b"POINTS"][0])
stride = sum(int(s) * int(c) for s, c in zip(fields[b"SIZE"], fields[b"COUNT"])) // 4
pts = np.frombuffer(body, dtype="<f4", count=n * stride).reshape(n, stride)[:, :3]
rows, cols = np.nonzero(d > 0)
z = d[rows, cols]
cam = np.stack([(cols - 319.5) / 525.0 * z, (rows - 239.5) / 525.0 * z, z], axis=1)
world = np.stack([cam[:, 0], -cam[:, 1], 0.7 - cam[:, 2]], axis=1)
assert n == len(z) and np.abs(pts - world).max() < 1e-5, np.abs(pts - world).max()
man = json.load(open(out + "/manifest.json"))
assert man["schema"] == "graspscope.manifest/1" and man["made_by"]["subcommand"] == "render"
paths = {a["path"] for a in man["artifacts"]}
assert {"depth.npy", "cloud.pcd", "occupancy.bt", "scene.json"} <= paths, paths
print("ok")
)",
                                quoted(dir / "out"));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

TEST(RenderCommand, FormatsChooseTheFiles) {
  ScratchDir dir;
  render::write_mesh(render::make_cylinder(0.02, 0.08), dir / "c.stl");
  const auto result = run_graspscope("render " + quoted(dir / "c.stl") + " --out " +
                                     quoted(dir / "out") + " --formats npy");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"depth.npy", "manifest.json", "timings.json"}));
  const auto bad = run_graspscope("render " + quoted(dir / "c.stl") + " --out " +
                                  quoted(dir / "o2") + " --formats npy,jpeg");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown format 'jpeg'"), std::string::npos) << bad.err;
}

// --as-modelled: a round mesh rests as modelled, with no round-object warning; scene.json says so
// and lists the one pose. It excludes --stable-pose.
TEST(RenderCommand, AsModelledRestsTheMeshAsItIs) {
  ScratchDir dir;
  render::write_mesh(render::make_sphere(0.04, 4), dir / "ball.ply");
  const std::string base = "render " + quoted(dir / "ball.ply") + " --formats npy,scene --out ";
  const auto stable = run_graspscope(base + quoted(dir / "stable"));
  ASSERT_EQ(stable.exit_code, 0) << stable.err;
  EXPECT_NE(stable.err.find("no stable pose has p >= 0.01"), std::string::npos) << stable.err;
  const auto modelled = run_graspscope(base + quoted(dir / "modelled") + " --as-modelled");
  ASSERT_EQ(modelled.exit_code, 0) << modelled.err;
  EXPECT_EQ(modelled.err.find("stable pose"), std::string::npos) << modelled.err;
  const nlohmann::json object =
      nlohmann::json::parse(testing::read_text(dir / "modelled/scene.json"))["objects"][0];
  EXPECT_EQ(object["as_modelled"], true);
  ASSERT_EQ(object["stable_poses"].size(), 1u);
  EXPECT_EQ(object["stable_poses"][0]["probability"], 1.0);
  const auto both = run_graspscope(base + quoted(dir / "both") + " --as-modelled --stable-pose 1");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
  EXPECT_FALSE(fs::exists(dir / "both"));
}

// A render into a folder whose scene.json came from the same mesh reuses the stable poses there
// (every file the same bytes as when they were computed); a changed mesh, a scene.json that
// cannot be read, or one from a mesh resting as modelled, gets them computed afresh.
TEST(RenderCommand, StablePosesOfTheSameMeshAreReusedFromTheFoldersSceneJson) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.045, 0.06}), dir / "box.obj");
  const std::string command =
      "render " + quoted(dir / "box.obj") + " --formats npy,scene --json --out ";
  const auto reused = [&](const fs::path& out) {
    const auto r = run_graspscope(command + quoted(out));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out)["stable_poses_reused"];
  };
  const auto files = [&](const fs::path& out) {
    std::map<std::string, std::string> bytes;
    for (const char* name : {"depth.npy", "scene.json", "manifest.json"})
      bytes[name] = testing::read_text(out / name);
    return bytes;
  };
  EXPECT_EQ(reused(dir / "out"), nlohmann::json::array());
  const auto computed = files(dir / "out");
  const nlohmann::json scene = nlohmann::json::parse(computed.at("scene.json"));
  const nlohmann::json& box = scene["objects"][0];
  ASSERT_TRUE(box["mesh_hash"].is_string());
  EXPECT_EQ(box["mesh_hash"].get<std::string>().size(), 16u);
  ASSERT_EQ(box["stable_poses"].size(), 6u);  // a box rests on any of its faces
  EXPECT_EQ(reused(dir / "out"), nlohmann::json::array({"box"}));
  EXPECT_EQ(files(dir / "out"), computed);
  // What is reused is what the file says: a probability changed there (still in order) comes
  // back.
  nlohmann::json marked = scene;
  nlohmann::json& listed = marked["objects"][0]["stable_poses"];
  const double mark =
      (listed[0]["probability"].get<double>() + listed[2]["probability"].get<double>()) / 2;
  ASSERT_NE(mark, listed[1]["probability"].get<double>());
  listed[1]["probability"] = mark;
  testing::write_text(dir / "out/scene.json", marked.dump());
  EXPECT_EQ(reused(dir / "out"), nlohmann::json::array({"box"}));
  const auto again = nlohmann::json::parse(testing::read_text(dir / "out/scene.json"));
  EXPECT_EQ(again["objects"][0]["stable_poses"][1]["probability"], mark);
  // Another mesh under the same name has another key: its poses are computed.
  render::write_mesh(render::make_box({0.03, 0.045, 0.07}), dir / "box.obj");
  EXPECT_EQ(reused(dir / "out"), nlohmann::json::array());
  const auto other = nlohmann::json::parse(testing::read_text(dir / "out/scene.json"));
  EXPECT_NE(other["objects"][0]["mesh_hash"], box["mesh_hash"]);
  EXPECT_NE(other["objects"][0]["stable_poses"][1]["probability"], mark);
  // Poses out of order are not what graspscope wrote: a warning, and computed again.
  nlohmann::json unordered = other;
  std::swap(unordered["objects"][0]["stable_poses"][0], unordered["objects"][0]["stable_poses"][5]);
  testing::write_text(dir / "out/scene.json", unordered.dump());
  const auto swapped = run_graspscope(command + quoted(dir / "out"));
  ASSERT_EQ(swapped.exit_code, 0) << swapped.err;
  EXPECT_EQ(nlohmann::json::parse(swapped.out)["stable_poses_reused"], nlohmann::json::array());
  EXPECT_NE(swapped.out.find("most probable first"), std::string::npos) << swapped.out;
  EXPECT_EQ(nlohmann::json::parse(testing::read_text(dir / "out/scene.json")), other);
  // A scene.json that cannot be read is a warning naming it, and the poses are computed.
  testing::write_text(dir / "out/scene.json", "{\"objects\": [{\"mesh_hash\": 7}]}");
  const auto damaged = run_graspscope(command + quoted(dir / "out"));
  ASSERT_EQ(damaged.exit_code, 0) << damaged.err;
  const nlohmann::json summary = nlohmann::json::parse(damaged.out);
  EXPECT_EQ(summary["stable_poses_reused"], nlohmann::json::array());
  ASSERT_EQ(summary["warnings"].size(), 1u) << summary.dump();
  const std::string warning = summary["warnings"][0];
  EXPECT_NE(warning.find((dir / "out/scene.json").string()), std::string::npos) << warning;
  EXPECT_NE(warning.find("objects[0].mesh_hash"), std::string::npos) << warning;
  EXPECT_NE(warning.find("computed again"), std::string::npos) << warning;
  // A mesh resting as modelled has no stable poses to keep.
  const auto modelled = run_graspscope(command + quoted(dir / "modelled") + " --as-modelled");
  ASSERT_EQ(modelled.exit_code, 0) << modelled.err;
  EXPECT_TRUE(nlohmann::json::parse(
                  testing::read_text(dir / "modelled/scene.json"))["objects"][0]["mesh_hash"]
                  .is_null());
  const auto twice = run_graspscope(command + quoted(dir / "modelled") + " --as-modelled");
  EXPECT_EQ(nlohmann::json::parse(twice.out)["stable_poses_reused"], nlohmann::json::array());
}

TEST(RenderCommand, ViewsAreSeededAndReproducible) {
  ScratchDir dir;
  render::write_mesh(render::make_mug(0.035, 0.09, 0.005, 24), dir / "mug.ply");
  const std::string args = "render " + quoted(dir / "mug.ply") +
                           " --views 3 --noise --seed 4 --formats npy,camera --out ";
  const auto first = run_graspscope(args + quoted(dir / "a"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(first.err.find("render views"), std::string::npos) << "no progress off a terminal";
  ASSERT_EQ(run_graspscope(args + quoted(dir / "b")).exit_code, 0);
  const auto other =
      run_graspscope("render " + quoted(dir / "mug.ply") +
                     " --views 3 --noise --seed 5 --formats npy,camera --out " + quoted(dir / "c"));
  ASSERT_EQ(other.exit_code, 0) << other.err;
  for (const char* view : {"00000", "00001", "00002"}) {
    for (const char* file : {"depth.npy", "camera.tf"}) {
      const fs::path rel = fs::path("views") / view / file;
      ASSERT_TRUE(fs::exists(dir / "a" / rel)) << rel;
      EXPECT_EQ(testing::read_text(dir / "a" / rel), testing::read_text(dir / "b" / rel)) << rel;
      EXPECT_NE(testing::read_text(dir / "a" / rel), testing::read_text(dir / "c" / rel)) << rel;
    }
  }
  EXPECT_EQ(testing::read_text(dir / "a/manifest.json"),
            testing::read_text(dir / "b/manifest.json"));
  EXPECT_NE(testing::read_text(dir / "a/views/00000/camera.tf"),
            testing::read_text(dir / "a/views/00001/camera.tf"));
  EXPECT_FALSE(fs::exists(dir / "a/views/00003"));
  // frames.json records each view's coordinates and the noise it got.
  const auto frames = nlohmann::json::parse(testing::read_text(dir / "a/frames.json"));
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[1]["folder"], "views/00001/");
  const double radius = frames[1]["view"]["radius_m"];
  EXPECT_GE(radius, 0.65);
  EXPECT_LE(radius, 0.75);
  EXPECT_GT(frames[2]["noise"]["gamma_factor"].get<double>(), 0.8);
}

TEST(RenderCommand, CameraOptionsAndFiles) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.04, 0.04, 0.04}), dir / "cube.off");
  testing::write_text(dir / "k.intr",
                      R"({"_fx": 300, "_fy": 300, "_cx": 99.5, "_cy": 79.5, "_skew": 0,
    "_width": 200, "_height": 160, "_frame": "camera", "_K": 0})");
  auto result = run_graspscope(
      "render " + quoted(dir / "cube.off") + " --intrinsics " + quoted(dir / "k.intr") +
      " --fx 310 --camera-height 0.5 --no-table --formats npy,camera --backend raycast --json "
      "--out " +
      quoted(dir / "out"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  EXPECT_EQ(summary["frames"], 1);
  EXPECT_EQ(summary["renderer"].get<std::string>().rfind("ray cast (", 0), 0u);
  const auto check = run_python(R"(
import sys, json, numpy as np
d = np.load(sys.argv[1] + "/depth.npy")
assert d.shape == (160, 200) and d[0, 0] == 0.0 and abs(d[80, 100] - 0.46) < 5e-4, (d.shape, d[0, 0], d[80, 100])
assert json.load(open(sys.argv[1] + "/camera.intr"))["_fx"] == 310
print("ok")
)",
                                quoted(dir / "out"));
  EXPECT_EQ(check.out, "ok\n") << check.err;
  // A camera pose file replaces the top-down camera.
  testing::write_text(dir / "pose.tf", "camera\nworld\n0 0 0.9\n1 0 0\n0 -1 0\n0 0 -1\n");
  result = run_graspscope("render " + quoted(dir / "cube.off") + " --camera-pose " +
                          quoted(dir / "pose.tf") + " --formats npy --out " + quoted(dir / "p"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto pose_check = run_python(R"(
import sys, numpy as np
d = np.load(sys.argv[1] + "/depth.npy")
assert abs(d[240, 320] - 0.86) < 5e-4 and abs(d[0, 0] - 0.9) < 5e-4, (d[240, 320], d[0, 0])
print("ok")
)",
                                     quoted(dir / "p"));
  EXPECT_EQ(pose_check.out, "ok\n") << pose_check.err;
}

// The help text of one option: its line and the wrapped description lines under it.
std::string option_help(const std::string& help, const std::string& option) {
  const auto start = help.find("  " + option);
  if (start == std::string::npos) return "";
  const auto end = help.find("\n  -", start + 1);
  return help.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

TEST(RenderCommand, HelpExplainsEveryOptionWithDefaultsAndUnits) {
  const auto result = run_graspscope("render --help");
  EXPECT_EQ(result.exit_code, 0);
  // Each option's own entry names its default and, where it has one, its unit.
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected = {
      {"--scale", {"=1"}},
      {"--fit-size", {"metres"}},
      {"--stable-pose", {"=0"}},
      {"--camera-height", {"=0.7", "metres"}},
      {"--width", {"=640", "pixels"}},
      {"--height", {"=480", "pixels"}},
      {"--fx", {"=525", "pixels"}},
      {"--fy", {"=525"}},
      {"--cx", {"=319.5"}},
      {"--cy", {"=239.5"}},
      {"--seed", {"=0"}},
      {"--views", {"=0"}},
      {"--formats", {"=default"}},
      {"--cloud-frame", {"=world"}},
      {"--octree-resolution", {"=0.005", "metres"}},
      {"--noise", {"0.005 m"}},
      {"--intrinsics", {".intr"}},
      {"--camera-pose", {".tf"}},
      {"--no-table", {"table"}}};
  for (const auto& [option, fragments] : expected) {
    const std::string entry = option_help(result.out, option);
    ASSERT_FALSE(entry.empty()) << option << " is missing from the help";
    for (const auto& fragment : fragments) {
      EXPECT_NE(entry.find(fragment), std::string::npos)
          << option << " help lacks " << fragment << ":\n"
          << entry;
    }
  }
  const auto top = run_graspscope("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("render"), std::string::npos);
  EXPECT_NE(top.out.find("demo"), std::string::npos);
}

}  // namespace
}  // namespace graspscope
