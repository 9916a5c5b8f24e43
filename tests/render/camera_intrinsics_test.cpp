#include "graspscope/render/camera_intrinsics.hpp"

#include <gtest/gtest.h>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::render {
namespace {

using testing::ScratchDir;
using testing::write_text;

TEST(CameraIntrinsics, PrimesenseDefault) {
  const CameraIntrinsics k = primesense_intrinsics();
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_EQ(k.fx, 525.0);
  EXPECT_EQ(k.cx, 319.5);
  EXPECT_EQ(k.cy, 239.5);
  // The principal point lies on the optical axis.
  EXPECT_LT((k.project({0, 0, 0.7}) - Eigen::Vector2d(319.5, 239.5)).norm(), 1e-12);
}

TEST(CameraIntrinsics, ProjectMatchesKAndDeprojectInvertsIt) {
  CameraIntrinsics k;
  k.fx = 600;
  k.fy = 580;
  k.cx = 300;
  k.cy = 250;
  k.skew = 2.5;
  const Eigen::Vector3d p(0.12, -0.07, 0.81);
  const Eigen::Vector3d homogeneous = k.K() * p;
  EXPECT_LT((k.project(p) - homogeneous.head<2>() / homogeneous.z()).norm(), 1e-12);
  EXPECT_LT((k.deproject(k.project(p), p.z()) - p).norm(), 1e-12);
}

TEST(CameraIntrinsics, IntrFileRoundTripAndPythonReadsIt) {
  ScratchDir dir;
  CameraIntrinsics k;
  k.frame = "primesense_overhead";
  k.fx = 520.5;
  k.skew = 0.25;
  k.width = 600;
  k.height = 600;
  write_intrinsics(k, dir / "c.intr");
  const CameraIntrinsics back = read_intrinsics(dir / "c.intr");
  EXPECT_EQ(back.frame, k.frame);
  EXPECT_EQ(back.fx, 520.5);
  EXPECT_EQ(back.skew, 0.25);
  EXPECT_EQ(back.width, 600);
  const auto result = testing::run_python(R"(
import json, sys
d = json.load(open(sys.argv[1]))
assert set(d) == {"_fx", "_fy", "_cx", "_cy", "_skew", "_height", "_width", "_frame", "_K"}, d
assert d["_fx"] == 520.5 and d["_width"] == 600 and d["_frame"] == "primesense_overhead"
print("ok")
)",
                                          (dir / "c.intr").string());
  EXPECT_EQ(result.out, "ok\n") << result.err;
}

TEST(CameraIntrinsics, BadIntrFilesAreErrors) {
  ScratchDir dir;
  auto expect_bad = [&](const std::string& text, const std::string& reason) {
    write_text(dir / "bad.intr", text);
    testing::expect_file_error([&] { read_intrinsics(dir / "bad.intr"); }, dir / "bad.intr",
                               reason);
  };
  expect_bad("{\"_fx\": 1", "invalid JSON");
  expect_bad("[]", "expected a JSON object");
  expect_bad("{\"_fy\": 5, \"_cx\": 1, \"_cy\": 1, \"_width\": 4, \"_height\": 4}",
             "missing key '_fx'");
  expect_bad("{\"_fx\": \"a\", \"_cx\": 1, \"_cy\": 1, \"_width\": 4, \"_height\": 4}",
             "'_fx' must be a number");
  expect_bad("{\"_fx\": -5, \"_cx\": 1, \"_cy\": 1, \"_width\": 4, \"_height\": 4}",
             "must be positive");
  expect_bad("{\"_fx\": 5, \"_cx\": 1, \"_cy\": 1, \"_width\": 4.5, \"_height\": 4}",
             "whole numbers");
}

}  // namespace
}  // namespace graspscope::render
