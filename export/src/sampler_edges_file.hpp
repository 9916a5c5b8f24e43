// The sampler's edge points as a file (sampler_edges.npy: N x 4 float64 x, y, nx, ny), written by
// `run` and `sample` and read back by `figure sampling`.
#pragma once

#include <filesystem>
#include <vector>

#include "graspscope/sessions/antipodal_sampler.hpp"

namespace graspscope::exporting {

inline constexpr char kSamplerEdgesFile[] = "sampler_edges.npy";

void write_sampler_edges_file(const std::vector<sessions::EdgePoint>& points,
                              const std::filesystem::path& path);
// Error naming the file when it is missing or not a float64 N x 4 array.
std::vector<sessions::EdgePoint> read_sampler_edges_file(const std::filesystem::path& path);

}  // namespace graspscope::exporting
