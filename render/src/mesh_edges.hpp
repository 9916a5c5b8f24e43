// The edges of a triangle list, gathered by sorting: each use of an undirected edge by a
// triangle, grouped so that the uses of one edge are adjacent. Shared by closedness checks and
// hull-face adjacency.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace graspscope::render {

struct EdgeUse {
  std::uint64_t key;  // min vertex << 32 | max vertex
  int triangle;
  int corner;    // the edge runs from corner to corner + 1 (mod 3)
  bool forward;  // the triangle runs the edge from its smaller to its larger vertex
};

// Sorted by key (then triangle), so equal keys are contiguous.
std::vector<EdgeUse> sorted_edge_uses(const std::vector<Eigen::Vector3i>& triangles);

}  // namespace graspscope::render
