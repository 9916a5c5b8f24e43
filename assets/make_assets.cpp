// Writes the meshes of assets/meshes/ from the project's own primitives, each in several formats:
//   make_assets OUT_DIR
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_assets OUT_DIR\n");
    return 2;
  }
  using namespace graspscope::render;
  const std::filesystem::path out = argv[1];
  const std::vector<std::pair<std::string, TriangleMesh>> meshes = {
      {"box", make_box({0.03, 0.045, 0.06})},
      {"cylinder", make_cylinder(0.02, 0.08, 48)},
      {"sphere", make_sphere(0.025, 3)},
      {"mug", make_mug(0.035, 0.09, 0.005, 48)},
      {"l_shape", make_l_shape(0.08, 0.06, 0.02, 0.025)},
      {"plate", make_box({0.12, 0.08, 0.005})},
  };
  const std::vector<std::pair<std::string, std::vector<std::string>>> formats = {
      {"box", {".obj", ".stl"}}, {"cylinder", {".stl", ".ply"}}, {"sphere", {".ply", ".off"}},
      {"mug", {".obj", ".dae"}}, {"l_shape", {".off", ".glb"}},  {"plate", {".stl", ".obj"}},
  };
  try {
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      for (const auto& ext : formats[i].second)
        write_mesh(meshes[i].second, out / (meshes[i].first + ext));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_assets: %s\n", e.what());
    return 1;
  }
  return 0;
}
