#include "sampler_edges_file.hpp"

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"

namespace graspscope::exporting {

void write_sampler_edges_file(const std::vector<sessions::EdgePoint>& points,
                              const std::filesystem::path& path) {
  std::vector<double> edges;
  for (const auto& e : points)
    edges.insert(edges.end(), {e.pixel.x(), e.pixel.y(), e.normal.x(), e.normal.y()});
  write_npy(path, NpyType::kFloat64, {points.size(), 4}, edges.data());
}

std::vector<sessions::EdgePoint> read_sampler_edges_file(const std::filesystem::path& path) {
  const NpyArray a = read_npy(path);
  if (a.type != NpyType::kFloat64 || a.shape.size() != 2 || a.shape[1] != 4)
    throw_file_error(path, "expected a float64 N x 4 array of x, y, nx, ny");
  const auto v = a.values<double>();
  std::vector<sessions::EdgePoint> edges;
  for (std::size_t i = 0; i < a.shape[0]; ++i)
    edges.push_back({{v[4 * i], v[4 * i + 1]}, {v[4 * i + 2], v[4 * i + 3]}});
  return edges;
}

}  // namespace graspscope::exporting
