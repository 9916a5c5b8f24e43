#include "session_run.hpp"

#include <iostream>

#include "graspscope/core/manifest.hpp"
#include "graspscope/export/session_folder.hpp"
#include "graspscope/sessions/session_engine.hpp"

namespace graspscope::app {

int run_session_folder(sessions::SessionSpec spec, std::optional<std::uint64_t> seed,
                       const std::string& out, bool json, const std::string& subcommand,
                       const nlohmann::json& options) {
  if (seed) spec.seed = *seed;
  const sessions::SessionResults results = sessions::run_session(spec);
  Manifest manifest(subcommand, options, spec.seed);
  const exporting::SessionFolder folder = exporting::write_session_folder(results, out, manifest);
  const sessions::CemCandidate& best = results.cem.best();
  double total = 0.0;
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& t : folder.timings) {
    timings[t.stage] = t.seconds;
    total += t.seconds;
  }
  if (json) {
    std::cout << nlohmann::json{{"out", out},
                                {"report", folder.report.string()},
                                {"results", folder.results.string()},
                                {"best_expected", best.quality.expected},
                                {"best_class", best.quality.most_likely},
                                {"iterations", results.cem.iterations.size()},
                                {"seconds", timings},
                                {"warnings", results.warnings}}
                     .dump(2)
              << "\n";
    return 0;
  }
  for (const auto& w : results.warnings) std::cerr << "graspscope: warning: " << w << "\n";
  std::cerr << "graspscope: " << results.cem.iterations.size() - 1 << " CEM iterations from "
            << results.cem.iterations.front().candidates.size() << " seeds; best E "
            << best.quality.expected << " (class " << best.quality.most_likely << ") in " << total
            << " s\n";
  std::cout << folder.report.string() << "\n";
  return 0;
}

}  // namespace graspscope::app
