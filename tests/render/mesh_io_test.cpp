#include "graspscope/render/mesh_io.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

#include "graspscope/core/error.hpp"
#include "graspscope/render/mass_properties.hpp"
#include "graspscope/render/primitives.hpp"
#include "test_support.hpp"

namespace graspscope::render {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;
using testing::write_text;

class MeshFormats : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshFormats, RoundTripKeepsTheSolid) {
  ScratchDir dir;
  const TriangleMesh mug = make_mug(0.035, 0.09, 0.005, 24);
  const fs::path file = dir / ("mug" + GetParam());
  write_mesh(mug, file);
  const LoadedMesh loaded = load_mesh(file);
  EXPECT_TRUE(loaded.warnings.empty());
  EXPECT_EQ(loaded.mesh.triangles.size(), mug.triangles.size());
  const MassProperties expected = mass_properties(mug), got = mass_properties(loaded.mesh);
  EXPECT_TRUE(got.closed) << "welding must rebuild shared edges";
  EXPECT_NEAR(got.volume, expected.volume, 1e-6 * expected.volume);  // float32 storage
  EXPECT_LT((got.bounding_box.min() - expected.bounding_box.min()).norm(), 1e-7);
  EXPECT_LT((got.bounding_box.max() - expected.bounding_box.max()).norm(), 1e-7);
}

INSTANTIATE_TEST_SUITE_P(AllWritableFormats, MeshFormats,
                         ::testing::Values(".obj", ".stl", ".ply", ".off", ".dae", ".glb"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(MeshIo, ReadsTheProjectAssets) {
  for (const auto& entry : fs::directory_iterator(testing::source_dir() / "assets" / "meshes")) {
    const LoadedMesh loaded = load_mesh(entry.path());
    EXPECT_TRUE(mass_properties(loaded.mesh).closed) << entry.path();
  }
}

TEST(MeshIo, ScaleAndFitSize) {
  ScratchDir dir;
  write_mesh(make_box({10, 20, 40}), dir / "mm.stl");
  const LoadedMesh scaled = load_mesh(dir / "mm.stl", {.scale = 0.001, .fit_size = std::nullopt});
  EXPECT_NEAR(bounding_box(scaled.mesh).sizes().z(), 0.04, 1e-12);
  MeshLoadOptions fit;
  fit.fit_size = 0.1;
  const LoadedMesh fitted = load_mesh(dir / "mm.stl", fit);
  EXPECT_NEAR(bounding_box(fitted.mesh).sizes().maxCoeff(), 0.1, 1e-12);
  EXPECT_NEAR(bounding_box(fitted.mesh).sizes().x(), 0.025, 1e-12);
  EXPECT_NEAR(fitted.applied_scale, 0.1 / 40, 1e-15);
  EXPECT_THROW(load_mesh(dir / "mm.stl", {.scale = -1, .fit_size = std::nullopt}), Error);
  MeshLoadOptions both;
  both.scale = 2;
  both.fit_size = 1;
  EXPECT_THROW(load_mesh(dir / "mm.stl", both), Error);
}

TEST(MeshIo, DegenerateTrianglesAreDroppedWithAWarning) {
  ScratchDir dir;
  write_text(dir / "d.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nf 1 2 3\nf 1 2 4\n");
  const LoadedMesh loaded = load_mesh(dir / "d.obj");
  EXPECT_EQ(loaded.mesh.triangles.size(), 1u);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("dropped 1 degenerate"), std::string::npos);
}

// Every bad input: graspscope::Error whose message starts with the path and names the reason.
void expect_bad(const fs::path& path, const std::string& reason) {
  testing::expect_file_error([&] { load_mesh(path); }, path, reason);
}

std::string random_bytes(std::size_t n, unsigned seed) {
  std::mt19937 engine(seed);
  std::string bytes(n, '\0');
  for (auto& b : bytes) b = static_cast<char>(engine() & 0xff);
  return bytes;
}

TEST(MeshIo, InsideOutAndMixedWindingFilesAreOrientedWithAWarning) {
  ScratchDir dir;
  const TriangleMesh cylinder = make_cylinder(0.025, 0.08, 32);
  TriangleMesh inside_out = cylinder, mixed = cylinder;
  for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
  for (std::size_t t = 0; t < mixed.triangles.size(); t += 3)
    std::swap(mixed.triangles[t][1], mixed.triangles[t][2]);
  write_mesh(inside_out, dir / "inside_out.obj");
  write_mesh(mixed, dir / "mixed.stl");
  const double volume = signed_volume(cylinder);
  struct Case {
    fs::path file;
    std::string warning;
  };
  for (const Case& c : {Case{dir / "inside_out.obj", "wound inward"},
                        Case{dir / "mixed.stl", "flipped to agree"}}) {
    const LoadedMesh loaded = load_mesh(c.file);
    ASSERT_EQ(loaded.warnings.size(), 1u) << c.file;
    EXPECT_NE(loaded.warnings[0].find(c.file.string()), std::string::npos) << loaded.warnings[0];
    EXPECT_NE(loaded.warnings[0].find(c.warning), std::string::npos) << loaded.warnings[0];
    EXPECT_TRUE(edge_report(loaded.mesh).closed()) << c.file;
    EXPECT_NEAR(signed_volume(loaded.mesh), volume, 1e-6 * volume) << c.file;  // float32 files
  }
}

TEST(MeshIo, BadInputsAreErrorsNamingTheFile) {
  ScratchDir dir;
  expect_bad(dir / "missing.obj", "no such file");
  expect_bad(dir.path(), "is a folder");
  write_text(dir / "empty.stl", "");
  expect_bad(dir / "empty.stl", "is empty");

  // Truncated: a valid binary STL and binary PLY cut in half.
  write_mesh(make_sphere(0.05, 2), dir / "full.stl");
  write_mesh(make_sphere(0.05, 2), dir / "full.ply");
  for (const char* name : {"full.stl", "full.ply"}) {
    const std::string bytes = testing::read_text(dir / name);
    write_text(dir / ("cut_" + std::string(name)), bytes.substr(0, bytes.size() / 2));
  }
  expect_bad(dir / "cut_full.stl", "truncated");
  expect_bad(dir / "cut_full.ply", "truncated");

  // Random bytes under every extension.
  for (const char* ext :
       {".stl", ".ply", ".obj", ".off", ".dae", ".glb", ".gltf", ".3ds", ".xyz"}) {
    write_text(dir / ("random" + std::string(ext)), random_bytes(3000, 7));
    expect_bad(dir / ("random" + std::string(ext)), "");
  }

  // No triangles: points and lines only.
  write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n");
  expect_bad(dir / "points.obj", "no triangles");
  write_text(dir / "nofaces.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
  expect_bad(dir / "nofaces.ply", "");

  // Non-finite vertices.
  write_text(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_bad(dir / "nan.obj", "not finite");
  write_text(dir / "inf.off", "OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n");
  expect_bad(dir / "inf.off", "not finite");

  // Headers that claim more than the file can hold.
  write_text(dir / "claims.ply",
             "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
             "property float y\nproperty float z\nelement face 2000000000\n"
             "property list uchar int vertex_indices\nend_header\n" +
                 std::string(64, '\0'));
  expect_bad(dir / "claims.ply", "claims 1000000000 'vertex' elements");
  write_text(
      dir / "claims_ascii.ply",
      "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n");
  expect_bad(dir / "claims_ascii.ply", "claims 99999999999");
  write_text(dir / "claims.off", "OFF\n500000000 900000000 0\n0 0 0\n");
  expect_bad(dir / "claims.off", "claims 500000000 vertices");
  std::string stl(84, '\0');
  const std::uint32_t count = 4000000000u;
  std::memcpy(stl.data() + 80, &count, 4);
  write_text(dir / "claims.stl", stl + std::string(100, '\0'));
  expect_bad(dir / "claims.stl", "claims 4000000000 triangles");
  write_text(dir / "noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  expect_bad(dir / "noend.ply", "no end_header");
}

}  // namespace
}  // namespace graspscope::render
