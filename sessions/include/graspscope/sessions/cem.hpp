// The cross-entropy method over image grasps (thesis Algorithm 1, after gqcnn's
// CrossEntropyRobustGraspingPolicy): score the seeds, fit a Gaussian mixture to the elites'
// standardised [p1x, p1y, p2x, p2y, depth] features, draw new candidates on the objects, repeat,
// and keep a snapshot of every iteration.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/random_stream.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/gaussian_mixture.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/grasp_quality.hpp"

namespace graspscope::sessions {

// The outlier guard for thesis Figure 5.6b: an elite needs at least min_support other elites
// whose centres lie within radius pixels of its own (a local consensus), else it is dropped
// before the mixture is fitted.
struct OutlierGuard {
  bool enabled = false;
  double radius = 20.0;  // pixels
  int min_support = 2;
};

// Defaults: the thesis's configuration (grasp_ucl's cfg/grasp.yaml, after gqcnn's
// CrossEntropyRobustGraspingPolicy).
struct GRASPSCOPE_SESSIONS_API CemOptions {
  int seeds = 200;                  // M antipodal seeds
  int samples = 50;                 // candidates drawn from the mixture per iteration
  int iterations = 3;               // I
  double elite_fraction = 0.25;     // N = ceil(fraction * candidates) elites refit the mixture
  double component_fraction = 0.4;  // P = ceil(fraction * N) components
  int max_resamples = 100;          // draws per candidate until its centre is on the mask
  GaussianMixtureOptions mixture;   // components set per iteration from component_fraction
  OutlierGuard outlier_guard;
  void validate(const std::string& source) const;
};

struct CemCandidate {
  std::uint64_t id = 0;  // unique in the run: seeds keep theirs, drawn ones count on from them
  Grasp2D grasp;
  Quality quality;
  bool elite = false;    // refit the mixture (after the outlier guard)
  bool outlier = false;  // among the best, but dropped by the outlier guard
};

// The CEM's ranking of candidates (its elites, its final pick): higher E first, ties to the
// lower id.
GRASPSCOPE_SESSIONS_API bool ranks_above(const CemCandidate& a, const CemCandidate& b);

// The mixture an iteration's elites fitted, in feature units: [p1x, p1y, p2x, p2y] pixels and
// depth metres (EM ran on the features standardised by feature_mean and feature_std).
struct CemMixture {
  GaussianMixture standardised;
  Eigen::Matrix<double, 5, 1> feature_mean, feature_std;
  std::vector<Eigen::Matrix<double, 5, 1>> means;        // de-standardised
  std::vector<Eigen::Matrix<double, 5, 5>> covariances;  // de-standardised
};

struct CemIteration {
  int index = 0;  // 0: the seeds; i: the candidates drawn from iteration i - 1's mixture
  std::vector<CemCandidate> candidates;
  std::optional<CemMixture> mixture;  // none for the last iteration
  std::size_t rejected_draws = 0;     // draws whose centre fell off the image or the mask
  std::size_t unplaced = 0;           // candidates not placed within max_resamples draws
  // The outlier guard dropped every elite's support: it kept them all.
  bool guard_kept_all = false;
};

struct CemResult {
  std::vector<CemIteration> iterations;  // seeds, then one per mixture fit
  std::size_t best_iteration = 0;
  std::size_t best_index = 0;  // into that iteration's candidates
  const CemCandidate& best() const { return iterations[best_iteration].candidates[best_index]; }
};

// Scores grasps (with their ids, for reproducible per-grasp random streams).
using CemScorer = std::function<std::vector<Quality>(const std::vector<Grasp2D>& grasps,
                                                     const std::vector<std::uint64_t>& ids)>;
// Whether a drawn grasp may be a candidate (centre in the image and on the objects).
using CemAcceptance = std::function<bool(const Grasp2D& grasp)>;

// seeds and seed_ids of equal, non-zero length. The best grasp is the final iteration's argmax
// of E (ties to the lower id). RunError when the final iteration has no candidate.
GRASPSCOPE_SESSIONS_API CemResult run_cem(const std::vector<Grasp2D>& seeds,
                                          const std::vector<std::uint64_t>& seed_ids,
                                          const CemOptions& options,
                                          const render::CameraIntrinsics& k, double gripper_width,
                                          const CemScorer& score, const CemAcceptance& accept,
                                          RandomStream& random);

// A line for each iteration that drew fewer than options.samples candidates: how many, from
// which iteration's mixture, and why (draws whose centre fell off the image or the objects' mask,
// cem.max_resamples of them for each candidate left out); empty when every one was placed.
GRASPSCOPE_SESSIONS_API std::vector<std::string> cem_shortfalls(const CemResult& result,
                                                                const CemOptions& options);

}  // namespace graspscope::sessions
