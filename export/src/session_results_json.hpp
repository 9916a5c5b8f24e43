// results.json (schema graspscope.results/1): the one contract that figures, reports and later
// tools read - the resolved session, the camera, every CEM iteration's candidates with their
// distributions, E, class and elite flag, each iteration's mixture, the best grasp and the grasp
// function's summary. Timings are kept out (timings.json), so the same session and seed give the
// same bytes.
#pragma once

#include <nlohmann/json.hpp>

#include "graspscope/sessions/session_engine.hpp"

namespace graspscope::exporting {

// files: the names of the grasp function's grids and the frame files, relative to the folder.
nlohmann::json session_results_json(const sessions::SessionResults& results,
                                    const nlohmann::json& files);

}  // namespace graspscope::exporting
