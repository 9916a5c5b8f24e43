#include "session_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "graspscope/core/error.hpp"
#include "graspscope/core/manifest.hpp"
#include "graspscope/export/session_folder.hpp"
#include "graspscope/sessions/session_engine.hpp"

namespace graspscope::app {
namespace {

// What a session holds in memory grows with its candidates (every CEM iteration's, kept for the
// results and figures; about 2 KB each with their JSON) and its grasp-function grasps (about
// 1 KB each while scored); beyond kMaxSessionBytes it is refused before anything runs.
constexpr double kCandidateBytes = 2048.0;
constexpr double kGraspFunctionGraspBytes = 1024.0;
constexpr double kMaxSessionBytes = 16.0 * (1ull << 30);

void check_session_size(const sessions::SessionSpec& spec) {
  const auto& cem = spec.cem;
  const double runs = spec.compare ? 2.0 : 1.0;
  const double candidates =
      runs * (static_cast<double>(cem.seeds) + static_cast<double>(cem.samples) * cem.iterations);
  double grasps = 0.0;
  if (spec.grasp_function.enabled) {
    const auto& k = spec.scene.camera.intrinsics;
    const double step = std::max(spec.grasp_function.step, 1);
    grasps = std::ceil(k.width / step) * std::ceil(k.height / step) *
             std::max(spec.grasp_function.angles, 1);
  }
  const double bytes = candidates * kCandidateBytes + grasps * kGraspFunctionGraspBytes;
  if (bytes <= kMaxSessionBytes) return;
  char text[300];
  std::snprintf(text, sizeof text,
                "the session would need about %.1f GB (%.3g CEM candidates, %.3g grasp-function "
                "grasps), more than 16 GiB; lower cem.seeds, cem.samples, cem.iterations or "
                "grasp_function.step/angles, or give --force",
                bytes / 1e9, candidates, grasps);
  throw Error(text);
}

}  // namespace

int run_session_folder(sessions::SessionSpec spec, std::optional<std::uint64_t> seed,
                       const std::string& out, bool json, bool force, const std::string& subcommand,
                       const nlohmann::json& options) {
  if (seed) spec.seed = *seed;
  if (!force) check_session_size(spec);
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
