// Fuzz target: the mesh header checks (PLY, OFF, binary STL) that guard the importer.
#include "fuzz_support.hpp"
#include "mesh_header_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"mesh.ply", "mesh.off", "mesh.stl", "mesh.obj"};
  const auto path = graspscope::fuzz::scratch_file_named(kNames, data, size);
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::render::check_mesh_header(path); });
  return 0;
}
