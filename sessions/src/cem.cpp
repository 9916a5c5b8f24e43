#include "graspscope/sessions/cem.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

using Feature = Eigen::Matrix<double, 5, 1>;

std::size_t fraction_of(double fraction, std::size_t n) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(fraction * n - 1e-9)));
}

// Indices of the candidates by descending E, ties to the lower id.
std::vector<std::size_t> ranked(const std::vector<CemCandidate>& candidates) {
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return ranks_above(candidates[a], candidates[b]);
  });
  return order;
}

// The local-consensus test: elites with fewer than min_support other elites within radius pixels
// of their centre are outliers. Returns the kept ones (all of them when none would be kept).
std::vector<std::size_t> guarded(const std::vector<CemCandidate>& candidates,
                                 const std::vector<std::size_t>& elites, const OutlierGuard& guard,
                                 bool& kept_all) {
  kept_all = false;
  if (!guard.enabled) return elites;
  std::vector<std::size_t> kept;
  for (const std::size_t i : elites) {
    int support = 0;
    for (const std::size_t j : elites) {
      if (j != i &&
          (candidates[i].grasp.center - candidates[j].grasp.center).norm() <= guard.radius)
        ++support;
    }
    if (support >= guard.min_support) kept.push_back(i);
  }
  if (kept.empty()) {
    kept_all = true;
    return elites;
  }
  return kept;
}

CemMixture fit_mixture(const std::vector<Feature>& features, const CemOptions& options,
                       RandomStream& random) {
  CemMixture m;
  const double n = static_cast<double>(features.size());
  m.feature_mean.setZero();
  for (const Feature& f : features) m.feature_mean += f;
  m.feature_mean /= n;
  m.feature_std.setZero();
  for (const Feature& f : features) m.feature_std += (f - m.feature_mean).cwiseAbs2();
  m.feature_std = (m.feature_std / n).cwiseSqrt();
  for (int d = 0; d < 5; ++d)
    if (m.feature_std[d] < 1e-12) m.feature_std[d] = 1.0;  // as gqcnn: constant features stay
  std::vector<Eigen::VectorXd> standardised;
  for (const Feature& f : features)
    standardised.emplace_back((f - m.feature_mean).cwiseQuotient(m.feature_std));
  GaussianMixtureOptions mixture = options.mixture;
  mixture.components = static_cast<int>(fraction_of(options.component_fraction, features.size()));
  m.standardised = fit_gaussian_mixture(standardised, mixture, random);
  const Eigen::DiagonalMatrix<double, 5> scale(m.feature_std);
  for (int c = 0; c < m.standardised.components(); ++c) {
    const Feature mean = m.standardised.means[c];
    m.means.push_back(mean.cwiseProduct(m.feature_std) + m.feature_mean);
    const Eigen::Matrix<double, 5, 5> cov = m.standardised.covariances[c];
    m.covariances.push_back(scale * cov * scale);
  }
  return m;
}

}  // namespace

bool ranks_above(const CemCandidate& a, const CemCandidate& b) {
  return a.quality.expected != b.quality.expected ? a.quality.expected > b.quality.expected
                                                  : a.id < b.id;
}

void CemOptions::validate(const std::string& source) const {
  auto fail = [&](const char* key, const std::string& what) {
    throw Error(std::string(source).append(": cem.").append(key).append(": ").append(what));
  };
  if (seeds < 1) fail("seeds", "must be >= 1");
  if (samples < 1) fail("samples", "must be >= 1");
  if (iterations < 0) fail("iterations", "must be >= 0");
  if (!(elite_fraction > 0 && elite_fraction <= 1)) fail("elite_fraction", "must be in (0, 1]");
  if (!(component_fraction > 0 && component_fraction <= 1))
    fail("component_fraction", "must be in (0, 1]");
  if (max_resamples < 1) fail("max_resamples", "must be >= 1");
  if (outlier_guard.enabled && !(outlier_guard.radius > 0))
    fail("outlier_guard.radius", "must be positive pixels");
  if (outlier_guard.enabled && outlier_guard.min_support < 1)
    fail("outlier_guard.min_support", "must be >= 1");
  mixture.validate(source + ": cem");
}

CemResult run_cem(const std::vector<Grasp2D>& seeds, const std::vector<std::uint64_t>& seed_ids,
                  const CemOptions& options, const render::CameraIntrinsics& k,
                  double gripper_width, const CemScorer& score, const CemAcceptance& accept,
                  RandomStream& random) {
  GS_CHECK(!seeds.empty() && seeds.size() == seed_ids.size(), "seeds and ids");
  options.validate("cem");
  CemResult result;
  std::uint64_t next_id = *std::max_element(seed_ids.begin(), seed_ids.end()) + 1;
  std::vector<Grasp2D> grasps = seeds;
  std::vector<std::uint64_t> ids = seed_ids;
  CemIteration current;
  for (int index = 0;; ++index) {
    current.index = index;
    const std::vector<Quality> qualities = score(grasps, ids);
    GS_CHECK(qualities.size() == grasps.size(), "one quality per grasp");
    for (std::size_t i = 0; i < grasps.size(); ++i)
      current.candidates.push_back({ids[i], grasps[i], qualities[i]});
    if (index == options.iterations || current.candidates.empty()) break;

    // Elites: the best fraction, less the outliers; their mixture draws the next candidates.
    const std::vector<std::size_t> order = ranked(current.candidates);
    const std::vector<std::size_t> best(
        order.begin(), order.begin() + fraction_of(options.elite_fraction, order.size()));
    const std::vector<std::size_t> elites =
        guarded(current.candidates, best, options.outlier_guard, current.guard_kept_all);
    for (const std::size_t i : best) current.candidates[i].outlier = true;
    std::vector<Feature> features;
    for (const std::size_t i : elites) {
      current.candidates[i].elite = true;
      current.candidates[i].outlier = false;
      features.push_back(current.candidates[i].grasp.feature(k));
    }
    CemMixture mixture = fit_mixture(features, options, random);

    grasps.clear();
    ids.clear();
    for (int s = 0; s < options.samples; ++s) {
      bool placed = false;
      for (int draw = 0; draw < options.max_resamples && !placed; ++draw) {
        const Eigen::VectorXd standardised = mixture.standardised.sample(1, random).front();
        const Feature f =
            Feature(standardised).cwiseProduct(mixture.feature_std) + mixture.feature_mean;
        const Grasp2D g = Grasp2D::from_feature(f, gripper_width);
        placed = accept(g);
        if (placed) {
          grasps.push_back(g);
          ids.push_back(next_id++);
        } else {
          ++current.rejected_draws;
        }
      }
      current.unplaced += !placed;
    }
    current.mixture = std::move(mixture);
    result.iterations.push_back(std::move(current));
    current = CemIteration();
  }
  result.iterations.push_back(std::move(current));
  const CemIteration& last = result.iterations.back();
  if (last.candidates.empty())
    throw RunError("iteration " + std::to_string(last.index) +
                   " has no candidate: every draw of the previous mixture fell off the image or "
                   "the objects' mask");
  result.best_iteration = result.iterations.size() - 1;
  result.best_index = ranked(last.candidates).front();
  return result;
}

std::vector<std::string> cem_shortfalls(const CemResult& result, const CemOptions& options) {
  std::vector<std::string> lines;
  for (const CemIteration& it : result.iterations) {
    if (it.unplaced == 0) continue;
    const auto asked = static_cast<std::size_t>(options.samples);
    lines.push_back("CEM iteration " + std::to_string(it.index + 1) + ": " +
                    std::to_string(asked - it.unplaced) + " of " + std::to_string(asked) +
                    " candidates (cem.samples) placed; the mixture of iteration " +
                    std::to_string(it.index) + " ran dry for " + std::to_string(it.unplaced) +
                    ", each drawn cem.max_resamples = " + std::to_string(options.max_resamples) +
                    " times with its centre off the image or the objects' mask (" +
                    std::to_string(it.rejected_draws) + " such draws in all)");
  }
  return lines;
}

}  // namespace graspscope::sessions
