#include "graspscope/sessions/grasp_scorer.hpp"

#include <chrono>

#include "graspscope/core/error.hpp"
#include "graspscope/core/parallel.hpp"
#include "graspscope/sessions/grasp_crop.hpp"
#include "predictions_file.hpp"

namespace graspscope::sessions {
namespace {

std::vector<double> depths(const std::vector<Grasp2D>& grasps) {
  std::vector<double> out;
  for (const Grasp2D& g : grasps) out.push_back(g.depth);
  return out;
}

}  // namespace

GraspScorer::GraspScorer(const ScorerSpec& spec, const RandomStream& random,
                         const render::Scene& scene, const cv::Mat& depth)
    : spec_(spec), depth_(depth), random_(random) {
  switch (spec.kind) {
    case ScorerKind::kAnalytic:
      analytic_.emplace(scene, spec.analytic);
      classes_ = spec.analytic.bins.classes();
      break;
    case ScorerKind::kOnnx:
      network_.emplace(spec.model, spec.network);
      classes_ = network_->classes();
      break;
    case ScorerKind::kPredictions:
      break;
  }
}

std::vector<GraspScore> GraspScorer::score(const std::vector<Grasp2D>& grasps,
                                           const std::vector<std::uint64_t>& ids,
                                           Progress* progress) {
  GS_CHECK(ids.size() == grasps.size(), "an id for every grasp");
  const auto start = std::chrono::steady_clock::now();
  std::vector<GraspScore> scores(grasps.size());
  if (analytic_) {
    // On all cores: each grasp draws from its own stream and fills its own slot, so the scores
    // do not depend on the number of threads.
    parallel_for(grasps.size(), [&](std::size_t i) {
      RandomStream stream = random_.substream(ids[i]);
      scores[i].analytic = analytic_->score(grasps[i], stream);
      scores[i].quality = scores[i].analytic->quality;
      if (progress) progress->advance();
    });
  } else {
    const std::vector<Quality> q =
        network_
            ? network_->score(crops(grasps), depths(grasps))
            : read_predictions(spec_.predictions, std::vector<std::int64_t>(ids.begin(), ids.end()),
                               spec_.prediction_outputs);
    for (std::size_t i = 0; i < grasps.size(); ++i) scores[i].quality = q[i];
    if (!network_) classes_ = q.empty() ? 0 : static_cast<int>(q.front().p.size());
  }
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return scores;
}

std::vector<double> GraspScorer::expected(const std::vector<Grasp2D>& grasps) const {
  GS_CHECK(scores_any_grasp(), "a scorer of any grasp");
  std::vector<double> e;
  if (analytic_) {
    e.resize(grasps.size());
    parallel_for(grasps.size(),
                 [&](std::size_t i) { e[i] = analytic_->nominal(grasps[i]).quality.expected; });
  } else {
    for (const Quality& q : network_->score(crops(grasps), depths(grasps))) e.push_back(q.expected);
  }
  return e;
}

std::vector<cv::Mat> GraspScorer::crops(const std::vector<Grasp2D>& grasps) const {
  std::vector<cv::Mat> out;
  for (const Grasp2D& g : grasps) out.push_back(crop_grasp(depth_, g).depth);
  return out;
}

}  // namespace graspscope::sessions
