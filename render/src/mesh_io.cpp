#include "graspscope/render/mesh_io.hpp"

#include <assimp/config.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/input_bounds.hpp"
#include "graspscope/render/mesh_orientation.hpp"
#include "mesh_header_check.hpp"
#include "mesh_import.hpp"

namespace graspscope::render {
namespace fs = std::filesystem;
namespace {

// Welds vertices with identical coordinates so that per-face formats (STL) become indexed and
// closedness can be judged from shared edges; drops triangles of zero area (collapsed to an edge
// or a point, or with collinear corners).
TriangleMesh weld(const std::vector<Eigen::Vector3d>& corners, std::size_t* dropped) {
  TriangleMesh mesh;
  // Sort corner indices by position; runs of equal positions become one vertex, numbered in
  // order of first appearance so that the result does not depend on the sort.
  std::vector<int> order(corners.size());
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) {
    const auto &p = corners[a], &q = corners[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> first(corners.size());  // the first corner with the same position
  for (std::size_t i = 0; i < order.size(); ++i) {
    const bool same = i > 0 && corners[order[i]] == corners[order[i - 1]];
    first[order[i]] = same ? first[order[i - 1]] : order[i];
  }
  std::vector<int> remap(corners.size(), -1);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (remap[first[i]] < 0) {
      remap[first[i]] = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(corners[i]);
    }
    remap[i] = remap[first[i]];
  }
  *dropped = 0;
  for (std::size_t i = 0; i + 2 < corners.size(); i += 3) {
    const Eigen::Vector3i t(remap[i], remap[i + 1], remap[i + 2]);
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const bool zero_area =
        (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).squaredNorm() == 0.0;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || zero_area) {
      ++*dropped;
      continue;
    }
    mesh.triangles.push_back(t);
  }
  return mesh;
}

}  // namespace

void MeshLoadOptions::validate(const std::string& source) const {
  if (!std::isfinite(scale) || scale <= 0)
    throw Error(source + ": scale must be a positive number, got " + std::to_string(scale));
  if (fit_size && (!std::isfinite(*fit_size) || *fit_size <= 0))
    throw Error(source + ": fit-size must be a positive number of metres, got " +
                std::to_string(*fit_size));
  if (fit_size && scale != 1.0) throw Error(source + ": give either scale or fit-size, not both");
  if (!(import_time_limit > 0))
    throw Error(source + ": the importer's time limit must be positive seconds");
}

LoadedMesh load_mesh(const fs::path& path, const MeshLoadOptions& options) {
  options.validate(path.string());
  require_readable_file(path);
  if (fs::file_size(path) == 0) throw_file_error(path, "is empty");
  check_mesh_header(path);

  const std::vector<Eigen::Vector3d> corners =
      import_triangle_corners(path, options.import_time_limit);
  if (corners.empty()) throw_file_error(path, "contains no triangles");

  LoadedMesh loaded;
  std::size_t dropped = 0;
  loaded.mesh = weld(corners, &dropped);
  if (loaded.mesh.triangles.empty())
    throw_file_error(path, "contains only degenerate triangles (no surface area)");
  if (dropped > 0) {
    loaded.warnings.push_back(path.string() + ": dropped " + std::to_string(dropped) +
                              " degenerate triangles");
  }
  // Inside-out and mixed-winding files are common (Dex-Net's spray.obj, meshrender's pawn.obj);
  // every later stage trusts counter-clockwise = outward.
  for (const std::string& w : orientation_warnings(orient_outward(loaded.mesh)))
    loaded.warnings.push_back(path.string() + ": " + w);
  double factor = options.scale;
  if (options.fit_size) {
    const double extent = bounding_box(loaded.mesh).sizes().maxCoeff();
    if (!(extent > 0)) throw_file_error(path, "has zero extent; cannot fit it to a size");
    factor = *options.fit_size / extent;
  }
  scale_in_place(loaded.mesh, factor);
  const Eigen::AlignedBox3d box = bounding_box(loaded.mesh);
  const double reach = box.max().cwiseAbs().cwiseMax(box.min().cwiseAbs()).maxCoeff();
  if (!within_bound(reach, kMaxMetres)) {
    std::ostringstream what;
    what << "reaches " << reach << " m from the origin after scaling; meshes must lie within "
         << "+-1000 m (wrong --scale?)";
    throw_file_error(path, what.str());
  }
  loaded.applied_scale = factor;
  return loaded;
}

namespace {

void write_off(const TriangleMesh& mesh, const fs::path& path) {
  std::ostringstream out;
  out.precision(17);
  out << "OFF\n" << mesh.vertices.size() << ' ' << mesh.triangles.size() << " 0\n";
  for (const auto& v : mesh.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  write_file_atomically(path, out.str());
}

std::string exporter_format(const fs::path& path) {
  static const std::map<std::string, std::string> formats = {{".obj", "objnomtl"},
                                                             {".stl", "stlb"},
                                                             {".ply", "plyb"},
                                                             {".dae", "collada"},
                                                             {".glb", "glb2"}};
  const auto it = formats.find(lowercase_extension(path));
  if (it == formats.end())
    throw_file_error(path, "unsupported mesh output extension (use .obj .stl .ply .off .dae .glb)");
  return it->second;
}

}  // namespace

void write_mesh(const TriangleMesh& mesh, const fs::path& path) {
  if (lowercase_extension(path) == ".off") return write_off(mesh, path);
  const std::string format = exporter_format(path);

  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMaterials = 1;
  scene.mMeshes = new aiMesh* [1] { new aiMesh() };
  scene.mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mRootNode->mNumMeshes = 1;
  aiMesh& out = *scene.mMeshes[0];
  out.mMaterialIndex = 0;
  out.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out.mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  out.mVertices = new aiVector3D[out.mNumVertices];
  for (unsigned i = 0; i < out.mNumVertices; ++i) {
    const auto& v = mesh.vertices[i];
    out.mVertices[i] = aiVector3D(static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()),
                                  static_cast<ai_real>(v.z()));
  }
  out.mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  out.mFaces = new aiFace[out.mNumFaces];
  for (unsigned i = 0; i < out.mNumFaces; ++i) {
    out.mFaces[i].mNumIndices = 3;
    out.mFaces[i].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k)
      out.mFaces[i].mIndices[k] = static_cast<unsigned>(mesh.triangles[i][k]);
  }
  write_atomically(path, [&](const fs::path& tmp) {
    Assimp::Exporter exporter;
    if (exporter.Export(&scene, format, tmp.string()) != AI_SUCCESS)
      throw_file_error(path, std::string("cannot write mesh: ") + exporter.GetErrorString());
  });
}

}  // namespace graspscope::render
