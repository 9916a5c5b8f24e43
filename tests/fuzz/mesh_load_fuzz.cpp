// Fuzz target: the whole mesh loading path: header checks, the isolated importer, welding,
// orientation.
#include "fuzz_support.hpp"
#include "graspscope/render/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"mesh.ply",  "mesh.off", "mesh.stl", "mesh.obj",
                                       "mesh.gltf", "mesh.glb", "mesh.dae"};
  const auto path = graspscope::fuzz::scratch_file_named(kNames, data, size);
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::render::load_mesh(path, {}); });
  return 0;
}
