// qualities.json (schema graspscope.qualities/1): each grasp's distribution over the quality
// classes, its expected quality and most likely class, with the analytic scorer's epsilons and
// per-perturbation samples where that scorer made them; and a summary (docs/formats.md). The
// writer beside its reader.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/sessions/grasp_quality.hpp"
#include "graspscope/sessions/grasp_scorer.hpp"

namespace graspscope::exporting {

struct GRASPSCOPE_EXPORT_API QualitySummary {
  std::size_t grasps = 0;
  double mean_expected_quality = 0.0;
  std::vector<std::size_t> most_likely_counts;  // grasps per most likely class
  nlohmann::json to_json() const;
};

// ids[i] is scores[i]'s grasp id; scorer describes what scored them (kind and parameters); object
// names label the analytic scores' objects. Writes DIR/qualities.json and adds it to the manifest.
GRASPSCOPE_EXPORT_API QualitySummary write_qualities_file(
    const std::vector<std::int64_t>& ids, const std::vector<sessions::GraspScore>& scores,
    const nlohmann::json& scorer, const std::vector<std::string>& object_names,
    const std::filesystem::path& out, Manifest& manifest);

// What a reader of qualities.json needs: the scorer's description, the class values and each
// grasp's id and quality (the analytic details stay in the file).
struct QualitiesFile {
  nlohmann::json scorer;
  std::vector<double> class_values;
  std::vector<std::int64_t> ids;
  std::vector<sessions::Quality> qualities;
};
// Error naming the file and the key when it is not a complete graspscope.qualities/1 file.
GRASPSCOPE_EXPORT_API QualitiesFile read_qualities_file(const std::filesystem::path& path);

}  // namespace graspscope::exporting
