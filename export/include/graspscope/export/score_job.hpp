// `score` output folders: the grasps of a grasps.json scored (sessions::run_score), written as
// qualities.json with the scorer's description, qualities.png when there is a depth image, and
// manifest.json.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/export/qualities_file.hpp"
#include "graspscope/sessions/score_run.hpp"

namespace graspscope::exporting {

struct ScoreSummary {
  QualitySummary qualities;
  nlohmann::json scorer;  // as qualities.json describes it
};

// The scorer's kind ("analytic", "network", "predictions") and the parameters it ran with.
GRASPSCOPE_EXPORT_API nlohmann::json scorer_json(const sessions::ScoreSpec& spec,
                                                 const sessions::ScoreRun& run);

GRASPSCOPE_EXPORT_API ScoreSummary run_score_job(const std::filesystem::path& grasps_file,
                                                 const sessions::ScoreSpec& spec,
                                                 const std::filesystem::path& out,
                                                 Manifest& manifest);

}  // namespace graspscope::exporting
