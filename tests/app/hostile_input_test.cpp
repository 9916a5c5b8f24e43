// Hostile and extreme input (issue 21): each case exits 2 with one printable line naming the file
// and the problem, writes nothing, touches nothing outside its output and ends within a bound;
// never a crash, a hang, an internal check or a quote of another file's content.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <tuple>

#include "graspscope/core/npy.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::ScratchDir;
using testing::write_text;

const char kTetrahedron[] =
    "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

// Runs graspscope under a 60 s bound; the result's exit code is 124 when that ran out.
testing::CommandResult graspscope(const std::string& arguments) {
  return testing::run_command("timeout 60 " + quoted(GRASPSCOPE_BINARY) + " " + arguments);
}

// Exit 2, one line with no control characters naming `named` and saying `expect`, nothing at
// `out`.
void expect_refused(const std::string& arguments, const std::string& named,
                    const std::string& expect, const fs::path& out) {
  SCOPED_TRACE(arguments);
  const auto result = graspscope(arguments);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_TRUE(std::none_of(result.err.begin(), result.err.end() - 1, [](char c) {
    return static_cast<unsigned char>(c) < 0x20;
  })) << result.err;
  EXPECT_NE(result.err.find(named), std::string::npos) << result.err;
  EXPECT_NE(result.err.find(expect), std::string::npos)
      << result.err << " (expected " << expect << ")";
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written for bad input";
}

std::string ply_header(bool binary, int faces) {
  return std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
         " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
         "element face " +
         std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string binary_tetrahedron() {
  std::string ply = ply_header(true, 4);
  const float v[4][3] = {{0, 0, 0}, {0.05f, 0, 0}, {0, 0.05f, 0}, {0, 0, 0.05f}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  ply.append(reinterpret_cast<const char*>(v), sizeof v);
  for (const auto& face : f) {
    ply.push_back('\x03');
    ply.append(reinterpret_cast<const char*>(face), sizeof face);
  }
  return ply;
}

TEST(HostileInput, MeshesThatCrashedOrHungTheImporter) {
  ScratchDir dir;
  const fs::path out = dir / "out";
  auto render = [&](const std::string& name) {
    return "render " + quoted(dir / name) + " --out " + quoted(out);
  };
  write_text(dir / "zero.ply", ply_header(false, 5) +
                                   "0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n"
                                   "3 0 3 2\n3 1 2 3\n0\n                    \n");
  expect_refused(render("zero.ply"), (dir / "zero.ply").string(), "cannot read mesh", out);
  write_text(dir / "open.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
             "property float y\nproperty float z\nend_header");
  expect_refused(render("open.ply"), (dir / "open.ply").string(), "end_header line has no newline",
                 out);
  write_text(dir / "index.off", "OFF\n4 1 0\n0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 1 9\n");
  expect_refused(render("index.off"), (dir / "index.off").string(), "refers to vertex 9", out);

  // A valid binary PLY renders; the same header over random bytes is refused or read, never a
  // crash.
  write_text(dir / "tetra.ply", binary_tetrahedron());
  EXPECT_EQ(graspscope(render("tetra.ply")).exit_code, 0);
  fs::remove_all(out);
  std::mt19937 engine(21);
  for (int trial = 0; trial < 20; ++trial) {
    std::string ply = binary_tetrahedron();
    const std::size_t body = ply_header(true, 4).size();
    for (int k = 0; k < 8; ++k)
      ply[body + engine() % (ply.size() - body)] = static_cast<char>(engine());
    write_text(dir / "fuzzed.ply", ply);
    const auto result = graspscope(render("fuzzed.ply"));
    EXPECT_TRUE(result.exit_code == 0 || result.exit_code == 2) << trial << ": " << result.err;
    if (result.exit_code == 2) {
      EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    }
    fs::remove_all(out);
  }
}

TEST(HostileInput, MeshSideFilesAreReadOnlyBesideTheMeshAndNeverFromAFifo) {
  ScratchDir dir;
  fs::create_directories(dir / "secret");
  fs::create_directories(dir / "mesh");
  write_text(dir / "secret" / "shadow", "root:$6$SECRETHASH:19000:0:99999:7:::\n");
  const fs::path out = dir / "out";
  // A material library outside the folder, and one that is a FIFO beside the mesh: neither is
  // opened (a FIFO would block the importer), the geometry renders.
  write_text(dir / "mesh" / "leak.obj",
             "mtllib ../secret/shadow\nusemtl root\n" + std::string(kTetrahedron));
  ASSERT_EQ(::mkfifo((dir / "mesh" / "fifo.mtl").c_str(), 0600), 0);
  write_text(dir / "mesh" / "fifo.obj", "mtllib fifo.mtl\nusemtl x\n" + std::string(kTetrahedron));
  for (const char* name : {"leak.obj", "fifo.obj"}) {
    SCOPED_TRACE(name);
    const auto result =
        graspscope("render " + quoted(dir / "mesh" / name) + " --out " + quoted(out));
    EXPECT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(result.err.find("SECRET"), std::string::npos) << result.err;
    EXPECT_LT(result.seconds, 30.0);
    fs::remove_all(out);
  }
  // A broken OBJ that names the secret: its error quotes nothing of it.
  write_text(dir / "mesh" / "broken.obj", "mtllib ../secret/shadow\nf 1 2 3\n");
  const auto broken =
      graspscope("render " + quoted(dir / "mesh" / "broken.obj") + " --out " + quoted(out));
  EXPECT_EQ(broken.exit_code, 2) << broken.err;
  EXPECT_EQ(broken.err.find("SECRET"), std::string::npos) << broken.err;
  EXPECT_EQ(broken.err.find("root"), std::string::npos) << broken.err;
  // A glTF whose buffer is a FIFO, or a file outside its folder.
  const std::string gltf =
      R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "URI", "byteLength": 72}],
 "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
 "min": [0, 0, 0], "max": [0.05, 0.05, 0.05]},
 {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
  ASSERT_EQ(::mkfifo((dir / "mesh" / "buffer.bin").c_str(), 0600), 0);
  for (const auto& [name, uri] :
       {std::pair{"fifo.gltf", "buffer.bin"}, std::pair{"outside.gltf", "../secret/shadow"}}) {
    std::string text = gltf;
    text.replace(text.find("URI"), 3, uri);
    write_text(dir / "mesh" / name, text);
    expect_refused("render " + quoted(dir / "mesh" / name) + " --out " + quoted(out),
                   (dir / "mesh" / name).string(), "could not open", out);
  }
  // The mesh itself as a FIFO.
  ASSERT_EQ(::mkfifo((dir / "mesh" / "pipe.obj").c_str(), 0600), 0);
  expect_refused("render " + quoted(dir / "mesh" / "pipe.obj") + " --out " + quoted(out),
                 (dir / "mesh" / "pipe.obj").string(), "not a regular file", out);
}

TEST(HostileInput, ExtremeNumbersAreBadInputNotInternalChecks) {
  ScratchDir dir;
  write_text(dir / "box.obj", kTetrahedron);
  const std::string box = quoted(dir / "box.obj");
  const fs::path out = dir / "out";
  expect_refused("epsilon " + box + " --center 1e19,0,0 --axis 1,0,0", "--center", "1000", out);
  expect_refused("epsilon " + box + " --center 0,0,0 --axis 1,0,0 --width 1e19", "--width", "1000",
                 out);
  expect_refused("epsilon " + box + " --center 0,0,0 --axis 1,0,0 --robust 5 --grasp-sigma-t 1e300",
                 "--grasp-sigma-t", "[0, 1]", out);
  expect_refused("render " + box + " --scale 1e300 --out " + quoted(out),
                 (dir / "box.obj").string(), "+-1000 m", out);
  // A depth image with one pixel of 1e-30 m.
  std::vector<float> depth(640 * 480, 0.7f);
  depth[1000] = 1e-30f;
  write_npy(dir / "depth.npy", NpyType::kFloat32, {480, 640}, depth.data());
  expect_refused("sample " + quoted(dir / "depth.npy") + " --out " + quoted(out),
                 (dir / "depth.npy").string(), "within [1e-4, 1000]", out);
}

TEST(HostileInput, GraspFilesWithExtremeNumbersWriteNothing) {
  ScratchDir dir;
  write_text(dir / "box.obj", kTetrahedron);
  const fs::path sampled = dir / "sampled";
  ASSERT_EQ(graspscope("sample " + quoted(dir / "box.obj") + " --grasps 3 --out " + quoted(sampled))
                .exit_code,
            0);
  const std::string grasps = testing::read_text(sampled / "grasps.json");
  const fs::path out = dir / "out";
  struct Case {
    std::string find, replace, expect;
  };
  const std::vector<Case> cases = {
      {"\"center\": [", "\"center\": [4e9, ", "center"},
      {"\"depth\": ", "\"depth\": 1e20, \"d\": ", "depth"},
      {"\"width\": ", "\"width\": 1e20, \"w\": ", "width"},
      {"\"depth\": ", "\"depth\": 1e400, \"d\": ", "1e400"},
  };
  for (const Case& c : cases) {
    std::string text = grasps;
    const auto at = text.find(c.find);
    ASSERT_NE(at, std::string::npos) << c.find;
    text.replace(at, c.find.size(), c.replace);
    if (c.replace.rfind("\"center\"", 0) == 0) {  // [4e9, x, y] -> [4e9, y]
      const auto comma = text.find(',', at + c.replace.size());
      text.erase(at + c.replace.size(), comma - (at + c.replace.size()) + 1);
    }
    write_text(dir / "grasps.json", text);
    expect_refused("score " + quoted(dir / "grasps.json") + " --scene " +
                       quoted(sampled / "scene.yaml") + " --out " + quoted(out),
                   (dir / "grasps.json").string(), c.expect, out);
  }
  // A session whose seed grasps hold them.
  std::string text = grasps;
  text.replace(text.find("\"depth\": "), 9, "\"depth\": 1e20, \"d\": ");
  write_text(dir / "seeds.json", text);
  write_text(dir / "session.yaml",
             "scene:\n  objects:\n    - {mesh: box.obj}\nsampler:\n  grasps: "
             "seeds.json\ncem: {seeds: 3, samples: 3, iterations: 1}\n");
  expect_refused("run " + quoted(dir / "session.yaml") + " --out " + quoted(out),
                 (dir / "seeds.json").string(), "depth", out);
  expect_refused("session --check " + quoted(dir / "session.yaml"), (dir / "seeds.json").string(),
                 "depth", out);
}

TEST(HostileInput, OutputsNeverReplaceWhatIsNotARegularFile) {
  ScratchDir dir;
  write_text(dir / "metric.txt", "0\n0.001\n0.002\n0.003\n");
  ASSERT_EQ(::mkfifo((dir / "labels.npy").c_str(), 0600), 0);
  fs::create_directories(dir / "folder.npy");
  for (const char* name : {"labels.npy", "folder.npy"}) {
    expect_refused(
        "bins " + quoted(dir / "metric.txt") + " --classes 3 --labels-out " + quoted(dir / name),
        (dir / name).string(), "would replace it", dir / "none");
  }
  EXPECT_TRUE(fs::is_fifo(dir / "labels.npy"));
  EXPECT_TRUE(fs::is_directory(dir / "folder.npy"));
  const auto empty = graspscope("render " + quoted(dir / "metric.txt") + " --out ''");
  EXPECT_EQ(empty.exit_code, 2) << empty.err;
  EXPECT_NE(empty.err.find("empty path"), std::string::npos) << empty.err;
}

TEST(HostileInput, BrokenPromisesOfExitTwo) {
  ScratchDir dir;
  const fs::path out = dir / "out";
  write_text(dir / "empty.txt", "");
  write_text(dir / "predicted.txt", "1\n");
  expect_refused(
      "confusion --truth " + quoted(dir / "empty.txt") + " --pred " + quoted(dir / "predicted.txt"),
      (dir / "empty.txt").string(), "no samples", out);
  // An .npy header with 'shape' twice; an .npz with two members of one name.
  const std::string header =
      "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), 'shape': (2,), }";
  std::string npy = "\x93NUMPY\x01";
  npy.push_back('\0');
  const std::string padded = header + std::string(118 - header.size(), ' ') + "\n";
  npy.push_back(static_cast<char>(padded.size()));
  npy.push_back('\0');
  npy += padded + std::string(16, '\0');
  write_text(dir / "twice.npy", npy);
  expect_refused("bins " + quoted(dir / "twice.npy"), (dir / "twice.npy").string(),
                 "'shape' appears twice", out);
  const auto made = testing::run_python(
      "import sys, zipfile, io, warnings, numpy as np\n"
      "warnings.simplefilter('ignore')\n"
      "def npy(a):\n  b = io.BytesIO(); np.save(b, a); return b.getvalue()\n"
      "with zipfile.ZipFile(sys.argv[1], 'w') as z:\n"
      "  z.writestr('q.npy', npy(np.zeros(2))); z.writestr('q.npy', npy(np.ones(3)))\n",
      quoted(dir / "twice.npz"));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  expect_refused("bins " + quoted(dir / "twice.npz"), (dir / "twice.npz").string(),
                 "two members named q", out);
  // A shard number beyond int range.
  fs::create_directories(dir / "dataset" / "tensors");
  write_text(dir / "dataset" / "tensors" / "grasp_metrics_99999999999.npz", "");
  expect_refused("audit " + quoted(dir / "dataset"), "grasp_metrics_99999999999.npz",
                 "beyond the range", out);
  // A session key with an ANSI escape: quoted, never echoed raw.
  write_text(dir / "ansi.yaml", "scene:\n  objects:\n    - {mesh: box.obj}\n\x1b[2Jevil: 1\n");
  expect_refused("session --check " + quoted(dir / "ansi.yaml"), (dir / "ansi.yaml").string(),
                 "\\x1b", out);
  // A figure of a tenth of an inch.
  const auto tiny = graspscope("figure grasps --in " + quoted(dir / "results.json") +
                               " --size 0.1 --out " + quoted(dir / "f.png"));
  EXPECT_EQ(tiny.exit_code, 2) << tiny.err;
  EXPECT_NE(tiny.err.find("--size"), std::string::npos) << tiny.err;
  EXPECT_FALSE(fs::exists(dir / "f.png"));
}

TEST(HostileInput, ResultsFiguresReadAreCheckedAsStrictlyAsRunWritesThem) {
  ScratchDir dir;
  write_text(dir / "box.obj", kTetrahedron);
  write_text(dir / "session.yaml",
             "scene:\n  objects:\n    - {mesh: box.obj}\n  camera: {image_width: 64, "
             "image_height: 48, fx: 60, fy: 60, cx: 31.5, cy: 23.5, height: 0.4}\n"
             "sampler: {min_distance_from_border: 4, downsample: 1}\n"
             "scorer:\n  analytic: {samples: 2}\ncem: {seeds: 6, samples: 4, iterations: 1}\n"
             "grasp_function: {enabled: false}\n");
  const fs::path run = dir / "run";
  const auto ran = graspscope("run " + quoted(dir / "session.yaml") + " --out " + quoted(run));
  ASSERT_EQ(ran.exit_code, 0) << ran.err;
  const std::string results = testing::read_text(run / "results.json");
  const fs::path out = dir / "figure.png";
  ASSERT_EQ(
      graspscope("figure grasps --in " + quoted(run / "results.json") + " --out " + quoted(out))
          .exit_code,
      0);
  fs::remove(out);
  using Edit = std::function<void(nlohmann::json&)>;
  const std::vector<std::pair<Edit, std::string>> cases = {
      {[](nlohmann::json& r) { r["iterations"][0]["candidates"][0]["class"] = 99; }, "class"},
      {[](nlohmann::json& r) {
         r["iterations"][0]["candidates"][0]["distribution"] = nlohmann::json::array();
       },
       "distribution"},
      {[](nlohmann::json& r) { r["frame"]["depth"] = "/dev/zero"; }, "outside its folder"},
      {[](nlohmann::json& r) { r["frame"]["depth"] = "../run/depth.npy"; }, "outside its folder"}};
  for (const auto& [edit, expect] : cases) {
    nlohmann::json r = nlohmann::json::parse(results);
    edit(r);
    write_text(run / "bad.json", r.dump());
    expect_refused("figure grasps --in " + quoted(run / "bad.json") + " --out " + quoted(out),
                   (run / "bad.json").string(), expect, out);
  }
}

// Options within their ranges that would ask for terabytes: refused up front with the estimate.
TEST(HostileInput, BoundedWorkIsEstimatedAndRefused) {
  ScratchDir dir;
  write_text(dir / "box.obj", kTetrahedron);
  const fs::path out = dir / "out";
  expect_refused("render " + quoted(dir / "box.obj") + " --views 1000000 --out " + quoted(out),
                 "--views 1000000", "6144.0 GB", out);
  write_text(dir / "huge.yaml",
             "scene:\n  objects:\n    - {mesh: box.obj}\n"
             "cem: {seeds: 100000, samples: 100000, iterations: 100}\n");
  expect_refused("run " + quoted(dir / "huge.yaml") + " --out " + quoted(out), "--force", "GB",
                 out);
  write_text(dir / "grid.yaml",
             "scene:\n  objects:\n    - {mesh: box.obj}\n  camera: {image_width: 8192, "
             "image_height: 8192}\ngrasp_function: {step: 1, angles: 180}\n");
  expect_refused("run " + quoted(dir / "grid.yaml") + " --out " + quoted(out), "grasp-function",
                 "GB", out);
}

// session --check passes only what run would start: it loads the meshes, finds their stable
// poses and imports the models.
TEST(HostileInput, SessionCheckRunsEveryCheckThatNeedsNoRendering) {
  ScratchDir dir;
  write_text(dir / "box.obj", kTetrahedron);
  ASSERT_EQ(::mkfifo((dir / "pipe.obj").c_str(), 0600), 0);
  write_text(dir / "model.onnx", "not a model");
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"missing.yaml", "scene:\n  objects:\n    - {mesh: none.obj}\n", "no such file"},
      {"fifo.yaml", "scene:\n  objects:\n    - {mesh: pipe.obj}\n", "not a regular file"},
      {"pose.yaml", "scene:\n  objects:\n    - {mesh: box.obj, stable_pose: 999}\n",
       "stable pose 999 does not exist"},
      {"model.yaml",
       "scene:\n  objects:\n    - {mesh: box.obj}\nscorer:\n  kind: onnx\n  onnx: {model: "
       "model.onnx}\n",
       "model.onnx"}};
  for (const auto& [name, text, expect] : cases) {
    write_text(dir / name, text);
    expect_refused("session --check " + quoted(dir / name), "", expect, dir / "none");
  }
  write_text(dir / "good.yaml", "scene:\n  objects:\n    - {mesh: box.obj}\n");
  EXPECT_EQ(graspscope("session --check " + quoted(dir / "good.yaml")).exit_code, 0);
}

}  // namespace
}  // namespace graspscope
