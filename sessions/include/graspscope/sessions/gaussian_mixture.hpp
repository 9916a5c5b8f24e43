// Gaussian mixtures with full covariances fitted by expectation-maximisation, as scikit-learn's
// GaussianMixture fits them for gqcnn's cross-entropy method: k-means++ initial means, uniform
// initial weights, reg_covar added to every covariance's diagonal; seeded, so fits and samples
// are reproducible. cv::ml::EM has neither reg_covar nor sampling, hence this.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "graspscope/core/random_stream.hpp"
#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

struct GRASPSCOPE_SESSIONS_API GaussianMixtureOptions {
  int components = 1;
  double reg_covar = 0.01;  // added to each covariance's diagonal (scikit-learn's reg_covar)
  int max_iterations = 100;
  double tolerance = 1e-3;  // stop when the mean log-likelihood per point improves less
  void validate(const std::string& source) const;
};

struct GRASPSCOPE_SESSIONS_API GaussianMixture {
  std::vector<double> weights;               // P, summing to 1
  std::vector<Eigen::VectorXd> means;        // P x D
  std::vector<Eigen::MatrixXd> covariances;  // P x D x D, symmetric positive definite
  int iterations = 0;                        // EM iterations run
  bool converged = false;
  double mean_log_likelihood = 0.0;  // per point, at the end of the fit

  int components() const { return static_cast<int>(weights.size()); }
  int dimension() const { return means.empty() ? 0 : static_cast<int>(means.front().size()); }
  // log p(x) under the mixture.
  double log_density(const Eigen::VectorXd& x) const;
  // n points drawn from the mixture (component by weight, then its Gaussian).
  std::vector<Eigen::VectorXd> sample(int n, RandomStream& random) const;
};

// points: N x D rows (N >= 1). Fewer distinct points than components fit one component per
// distinct point.
// Error when points have different dimensions or non-finite values.
GRASPSCOPE_SESSIONS_API GaussianMixture
fit_gaussian_mixture(const std::vector<Eigen::VectorXd>& points,
                     const GaussianMixtureOptions& options, RandomStream& random);

}  // namespace graspscope::sessions
