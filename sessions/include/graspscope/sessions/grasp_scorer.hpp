// A scorer as a ScorerSpec names it, behind one call: the quality distributions of grasps by id
// (with the analytic scorer's epsilons), and E of any grasp for the grasp function. `score` and
// the session engine score through it.
#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "graspscope/core/progress.hpp"
#include "graspscope/core/random_stream.hpp"
#include "graspscope/render/scene.hpp"
#include "graspscope/sessions/analytic_scorer.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/grasp_quality.hpp"
#include "graspscope/sessions/network_scorer.hpp"
#include "graspscope/sessions/scorer_spec.hpp"

namespace graspscope::sessions {

struct GraspScore {
  Quality quality;
  std::optional<AnalyticScore> analytic;  // the analytic scorer's epsilons and perturbations
};

class GRASPSCOPE_SESSIONS_API GraspScorer {
 public:
  // scene: the meshes of the analytic scorer; depth: H x W float32 metres, the image the
  // network's crops are cut from. The perturbations of grasp id are drawn from
  // random.substream(id), so two scorers given the same stream see the same draws per grasp.
  // Both are referenced, not copied. Error for a scorer that cannot be built (a bad model).
  GraspScorer(const ScorerSpec& spec, const RandomStream& random, const render::Scene& scene,
              const cv::Mat& depth);

  // Of the last scoring for a predictions file, whose classes are known once it is read.
  int classes() const { return classes_; }
  double seconds() const { return seconds_; }  // spent scoring so far

  // progress, when given, advances once per grasp the analytic scorer scores.
  std::vector<GraspScore> score(const std::vector<Grasp2D>& grasps,
                                const std::vector<std::uint64_t>& ids,
                                Progress* progress = nullptr);
  // The raw grasp function's values: the nominal grasp's class value (analytic) or the network's
  // E. Predictions know only their own grasps.
  std::vector<double> expected(const std::vector<Grasp2D>& grasps) const;
  bool scores_any_grasp() const { return analytic_ || network_; }

 private:
  std::vector<cv::Mat> crops(const std::vector<Grasp2D>& grasps) const;

  const ScorerSpec& spec_;
  const cv::Mat& depth_;
  RandomStream random_;
  std::optional<AnalyticScorer> analytic_;
  std::optional<NetworkScorer> network_;
  int classes_ = 0;
  double seconds_ = 0.0;
};

}  // namespace graspscope::sessions
