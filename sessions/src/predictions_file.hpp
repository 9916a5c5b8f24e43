// Per-grasp outputs of any model, made elsewhere, matched to grasps by id: a .npy array N x K
// (row i is grasp id i; an N-vector is a binary model's p(positive)), or a .csv file with a
// header naming an `id` column and K value columns. Logits or probabilities (grasp_quality.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp_quality.hpp"

namespace graspscope::sessions {

// One quality per requested grasp id, in that order. Errors name the file and the problem: an
// unknown format, a value that is not a number, a repeated id, an id with no row, ragged rows.
GRASPSCOPE_SESSIONS_INTERNAL std::vector<Quality> read_predictions(
    const std::filesystem::path& path, const std::vector<std::int64_t>& grasp_ids,
    ModelOutputs outputs);

}  // namespace graspscope::sessions
