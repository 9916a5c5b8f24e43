// qualities.json (schema graspscope.qualities/1): each grasp's distribution over the quality
// classes, its expected quality and most likely class, with the analytic scorer's epsilons and
// per-perturbation samples where that scorer made them; and a summary (docs/formats.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "graspscope/core/manifest.hpp"
#include "graspscope/render/scene.hpp"
#include "graspscope/sessions/analytic_scorer.hpp"
#include "graspscope/sessions/grasp_quality.hpp"

namespace graspscope::exporting {

struct ScoredGrasp {
  std::int64_t id = 0;
  sessions::Quality quality;
  std::optional<sessions::AnalyticScore> analytic;
};

struct QualitySummary {
  std::size_t grasps = 0;
  double mean_expected_quality = 0.0;
  std::vector<std::size_t> most_likely_counts;  // grasps per most likely class
  nlohmann::json to_json() const;
};

// scorer describes what scored them (kind and parameters); object names label the analytic
// scores' objects. Writes DIR/qualities.json and adds it to the manifest.
QualitySummary write_qualities_file(const std::vector<ScoredGrasp>& scored,
                                    const nlohmann::json& scorer,
                                    const std::vector<std::string>& object_names,
                                    const std::filesystem::path& out, Manifest& manifest);

}  // namespace graspscope::exporting
