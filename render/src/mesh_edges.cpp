#include "mesh_edges.hpp"

#include <algorithm>

namespace graspscope::render {

std::vector<EdgeUse> sorted_edge_uses(const std::vector<Eigen::Vector3i>& triangles) {
  std::vector<EdgeUse> uses;
  uses.reserve(triangles.size() * 3);
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(triangles[t][k]);
      const auto b = static_cast<std::uint32_t>(triangles[t][(k + 1) % 3]);
      const std::uint64_t key = std::uint64_t{std::min(a, b)} << 32 | std::max(a, b);
      uses.push_back({key, t, k, a < b});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
  });
  return uses;
}

}  // namespace graspscope::render
