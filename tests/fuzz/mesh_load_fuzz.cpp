// Fuzz target: the whole mesh loading path: header checks, the isolated importer, welding,
// orientation.
#include "fuzz_support.hpp"
#include "graspscope/render/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"mesh.ply",  "mesh.off", "mesh.stl", "mesh.obj",
                                       "mesh.gltf", "mesh.glb", "mesh.dae"};
  const auto path = graspscope::fuzz::scratch_file_named(kNames, data, size);
  // Within libFuzzer's -timeout (30 s): a file the importer spends longer on is refused.
  graspscope::render::MeshLoadOptions options;
  options.import_time_limit = 10;
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::render::load_mesh(path, options); });
  return 0;
}
