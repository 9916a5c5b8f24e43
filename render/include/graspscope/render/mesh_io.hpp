// Mesh files: every format assimp reads (OBJ, STL, PLY, OFF, DAE, glTF, ...) into one welded
// triangle mesh, with the unit settings that meshes from the wild need.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/render/export.hpp"
#include "graspscope/render/triangle_mesh.hpp"

namespace graspscope::render {

struct GRASPSCOPE_RENDER_API MeshLoadOptions {
  double scale = 1.0;              // multiply coordinates by this (e.g. 0.001 for millimetres)
  std::optional<double> fit_size;  // metres: scale so the largest bounding-box extent is this
  // Seconds the importer (a child process, mesh_import.hpp) may take before the file is refused.
  double import_time_limit = 120.0;
  // Error naming `source` when a value is out of range or both settings are given.
  void validate(const std::string& source) const;
};

struct LoadedMesh {
  TriangleMesh mesh;
  std::vector<std::string> warnings;  // e.g. degenerate triangles dropped, faces reoriented
  double applied_scale = 1.0;
};

// Throws graspscope::Error naming the file and the reason for every bad input: missing path,
// folder, FIFO or device, empty or truncated file, unreadable format (the importer runs in a child
// process: its crashes and hangs refuse the file too), no triangles, non-finite vertices, a mesh
// beyond +-1000 m after scaling, or a PLY,
// OFF or binary STL header that claims more elements than the file holds (checked before the
// importer allocates anything). Faces are wound consistently and outward (orient_outward), with
// a warning for each kind of repair.
GRASPSCOPE_RENDER_API LoadedMesh load_mesh(const std::filesystem::path& path,
                                           const MeshLoadOptions& options = {});

// Writes OFF natively and OBJ, STL (binary), PLY (binary), DAE and GLB through assimp's
// exporters, chosen by extension; atomically. (.gltf is left out: its side-car .bin could not be
// written atomically.)
GRASPSCOPE_RENDER_API void write_mesh(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace graspscope::render
