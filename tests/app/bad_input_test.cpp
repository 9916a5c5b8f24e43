// Bad input at the command line: one line on stderr naming the file and the problem, exit code 2,
// quickly and within bounded memory, and nothing written.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;
using testing::shell_quote;
using testing::write_text;

struct BadCase {
  std::string name;
  std::string content;  // written to the mesh file unless empty and not created
  std::string expect;   // in the error line
};

void expect_clean_failure(const std::string& arguments, const fs::path& named,
                          const std::string& expect, const fs::path& out) {
  // 1.5 GiB is plenty for a good mesh of this size, far too little for a header's claim of
  // billions of elements. Sanitizer builds reserve terabytes of shadow address space, so there
  // the limit is on resident memory instead.
#ifdef GRASPSCOPE_SANITIZE
  const std::string limit = "ASAN_OPTIONS=detect_leaks=0:hard_rss_limit_mb=1500 ";
#else
  const std::string limit = "ulimit -v 1500000; ";
#endif
  const auto result =
      testing::run_command(limit + shell_quote(GRASPSCOPE_BINARY) + " " + arguments);
  EXPECT_EQ(result.exit_code, 2) << arguments << "\n" << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_NE(result.err.find(named.string()), std::string::npos) << result.err;
  EXPECT_NE(result.err.find(expect), std::string::npos)
      << result.err << " (expected '" << expect << "')";
  EXPECT_LT(result.seconds, 10.0);
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written for bad input";
}

TEST(BadInput, MeshFilesGiveOneLineAndExitTwo) {
  ScratchDir dir;
  std::mt19937 engine(11);
  std::string noise(4096, '\0');
  for (auto& c : noise) c = static_cast<char>(engine());
  std::string stl(84, '\0');
  const std::uint32_t count = 3000000000u;
  std::memcpy(stl.data() + 80, &count, 4);
  const std::vector<BadCase> cases = {
      {"empty.obj", "", "is empty"},
      {"random.stl", noise, "binary STL header claims"},
      {"random.ply", noise, "cannot read mesh"},
      {"random.obj", noise, ""},
      {"lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n", "contains no triangles"},
      {"nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", "not finite"},
      {"claims.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
       "vertex_indices\n"
       "end_header\n" +
           std::string(100, '\0'),
       "claims 2000000000 'vertex' elements"},
      {"claims.off", "OFF\n900000000 900000000 0\n0 0 0\n", "claims 900000000 vertices"},
      {"claims.stl", stl + std::string(500, '\0'), "claims 3000000000 triangles"},
      {"truncated.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
       "no end_header"},
      // A PLY under another name is still read as PLY, so its header is still checked.
      {"claims.dat",
       "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n" +
           std::string(100, '\0'),
       "claims 2000000000 'vertex' elements"},
      {"triangle.obj", "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nf 1 2 3\n", "convex hull"},
      {"flat.obj", "v 0 0 0\nv 0.05 0 0\nv 0.05 0.05 0\nv 0 0.05 0\nf 1 2 3\nf 1 3 4\n", "flat"},
      {"collinear.obj", "v 0 0 0\nv 0.01 0 0\nv 0.02 0 0\nf 1 2 3\n", "degenerate"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    write_text(dir / c.name, c.content);
    const fs::path out = dir / ("out_" + c.name);
    expect_clean_failure(
        "render " + shell_quote((dir / c.name).string()) + " --out " + shell_quote(out.string()),
        dir / c.name, c.expect, out);
  }
  const fs::path out = dir / "out_missing";
  expect_clean_failure("render " + shell_quote((dir / "missing.stl").string()) + " --out " +
                           shell_quote(out.string()),
                       dir / "missing.stl", "no such file", out);
  expect_clean_failure(
      "render " + shell_quote(dir.path().string()) + " --out " + shell_quote(out.string()),
      dir.path(), "is a folder", out);
}

TEST(BadInput, CameraFilesAndValues) {
  ScratchDir dir;
  write_text(dir / "box.obj",
             "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  write_text(dir / "bad.intr", "{\"_fx\": 525");
  write_text(dir / "bad.tf", "camera\nworld\n0 0 0.7\n");
  const fs::path out = dir / "out";
  const std::string mesh =
      shell_quote((dir / "box.obj").string()) + " --out " + shell_quote(out.string());
  expect_clean_failure(
      "render " + mesh + " --intrinsics " + shell_quote((dir / "bad.intr").string()),
      dir / "bad.intr", "invalid JSON at line 1", out);
  expect_clean_failure(
      "render " + mesh + " --camera-pose " + shell_quote((dir / "bad.tf").string()), dir / "bad.tf",
      "expected 12 finite numbers", out);
  expect_clean_failure("render " + mesh + " --stable-pose 40", dir / "box.obj",
                       "stable pose 40 does not exist", out);
  expect_clean_failure("render " + mesh + " --octree-resolution 1e-7", "--octree-resolution",
                       "too fine", out);
  const auto usage = testing::run_graspscope("render " + mesh + " --fx -3");
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_NE(usage.err.find("fx"), std::string::npos) << usage.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(BadInput, EpsilonAndScoreInputs) {
  ScratchDir dir;
  write_text(dir / "box.obj",
             "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const fs::path out = dir / "out";
  const std::string box = shell_quote((dir / "box.obj").string());
  expect_clean_failure(
      "epsilon " + shell_quote((dir / "none.obj").string()) + " --center 0,0,0 --axis 1,0,0",
      dir / "none.obj", "", out);
  expect_clean_failure("epsilon " + box + " --center 0,0,0 --axis 0,0,0", "--axis", "non-zero",
                       out);
  const std::string to = " --out " + shell_quote(out.string());
  write_text(dir / "grasps.json", "{\"schema\": \"something/1\"}");
  expect_clean_failure(
      "score " + shell_quote((dir / "grasps.json").string()) + " --scene " + box + to,
      dir / "grasps.json", "not a grasps file", out);
  write_text(
      dir / "grasps.json",
      R"({"schema": "graspscope.grasps/1", "camera": {"intrinsics": {"_fx": 525, "_cx": 319.5,
 "_cy": 239.5, "_width": 640, "_height": 480}, "pose_camera_to_world": [[1, 0, 0, 0],
 [0, -1, 0, 0], [0, 0, -1, 0.7], [0, 0, 0, 1]]}, "grasps": [{"id": 4, "center": [320, 240],
 "angle": 0, "depth": 0.68, "width": 0.05}]})");
  const std::string grasps = shell_quote((dir / "grasps.json").string());
  write_text(dir / "p.csv", "id,p\n3,0.5\n");
  expect_clean_failure(
      "score " + grasps + " --predictions " + shell_quote((dir / "p.csv").string()) + to,
      dir / "p.csv", "no prediction for grasp id 4", out);
  expect_clean_failure("score " + grasps + " --model " + shell_quote((dir / "box.obj").string()) +
                           " --depth " + grasps + to,
                       dir / "grasps.json", "", out);
  expect_clean_failure("score " + grasps + to, "--scene", "exactly one", out);
  const auto both =
      testing::run_graspscope("score " + grasps + " --scene " + box + " --model m" + to);
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
}

TEST(BadInput, UsageErrorsExitTwo) {
  EXPECT_EQ(testing::run_graspscope("").exit_code, 2);
  EXPECT_EQ(testing::run_graspscope("render").exit_code, 2);
  EXPECT_EQ(testing::run_graspscope("frobnicate").exit_code, 2);
  const auto both = testing::run_graspscope("render x.obj --out o --scale 2 --fit-size 0.1");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
}

}  // namespace
}  // namespace graspscope
