// Expectation-maximisation for full-covariance Gaussian mixtures in log space, after
// scikit-learn's GaussianMixture: greedy k-means++ seeds, hard initial responsibilities,
// uniform initial weights, reg_covar on every diagonal.
#include "graspscope/sessions/gaussian_mixture.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <random>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// scikit-learn's floor on a component's responsibility sum.
constexpr double kMinResponsibility = 10 * std::numeric_limits<double>::epsilon();
constexpr double kLogTwoPi = 1.8378770664093454835606594728112;  // log(2 pi)

std::string number_text(double value) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  std::string message = source;
  message.append(": ").append(what);
  throw Error(message);
}

// log sum exp(values), exact for -inf entries and safe for large ones.
template <typename Values>
double log_sum_exp(const Values& values) {
  const double top = values.maxCoeff();
  if (!std::isfinite(top)) return top;
  return top + std::log((values.array() - top).exp().sum());
}

// Cholesky factors of a mixture's covariances; a factor that fails means a singular covariance.
void factor_covariances(const std::vector<MatrixXd>& covariances,
                        std::vector<Eigen::LLT<MatrixXd>>& factors, const char* context) {
  factors.resize(covariances.size());
  for (std::size_t k = 0; k < covariances.size(); ++k) {
    factors[k].compute(covariances[k]);
    if (factors[k].info() != Eigen::Success) {
      std::string what = "component ";
      what.append(std::to_string(k)).append(" has a covariance that is not positive definite");
      if (context != nullptr) {
        fail(context, what.append(" (its points do not span every dimension; increase reg_covar)"));
      }
      GS_CHECK(false, what);
    }
  }
}

// log N(x | mean, L L^T) for the columns of `diff` = x - mean, which is overwritten.
template <typename Out>
void log_gaussian_columns(const Eigen::LLT<MatrixXd>& factor, MatrixXd& diff, Out&& out) {
  factor.matrixL().solveInPlace(diff);
  const double half_log_det = factor.matrixLLT().diagonal().array().log().sum();
  const double constant = -0.5 * static_cast<double>(diff.rows()) * kLogTwoPi - half_log_det;
  out = (constant - 0.5 * diff.colwise().squaredNorm().array()).transpose().matrix();
}

// The fit's buffers, sized once: points as D x N columns, N x P responsibilities.
class Em {
 public:
  Em(const std::vector<VectorXd>& points, const GaussianMixtureOptions& options)
      : options_(options),
        x_(static_cast<Eigen::Index>(points.front().size()),
           static_cast<Eigen::Index>(points.size())) {
    for (std::size_t n = 0; n < points.size(); ++n)
      x_.col(static_cast<Eigen::Index>(n)) = points[n];
    diff_.resize(x_.rows(), x_.cols());
    weighted_.resize(x_.rows(), x_.cols());
  }

  int points() const { return static_cast<int>(x_.cols()); }

  // Greedy k-means++ (scikit-learn's kmeans_plusplus, 2 + log k local trials) up to `count`
  // centres; fewer when every point already coincides with a centre.
  std::vector<int> kmeans_plusplus(int count, RandomStream& random) const {
    const int n = points();
    const int trials = 2 + static_cast<int>(std::log(static_cast<double>(count)));
    std::vector<int> centres{
        static_cast<int>(std::uniform_int_distribution<int>(0, n - 1)(random.engine()))};
    std::vector<double> closest(n), cumulative(n), candidate(n), best(n);
    for (int i = 0; i < n; ++i) closest[i] = (x_.col(i) - x_.col(centres[0])).squaredNorm();
    while (static_cast<int>(centres.size()) < count) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) cumulative[i] = sum += closest[i];
      if (!(sum > 0)) break;  // only duplicates of the centres are left
      double best_potential = std::numeric_limits<double>::infinity();
      int best_id = -1;
      for (int t = 0; t < trials; ++t) {
        // upper_bound never lands on a point at distance 0, which is a centre already.
        const double r = random.uniform(0.0, sum);
        const int id = static_cast<int>(std::min<std::ptrdiff_t>(
            std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin(), n - 1));
        double potential = 0.0;
        for (int i = 0; i < n; ++i) {
          candidate[i] = std::min(closest[i], (x_.col(i) - x_.col(id)).squaredNorm());
          potential += candidate[i];
        }
        if (potential < best_potential) {
          best_potential = potential;
          best_id = id;
          best.swap(candidate);
        }
      }
      if (closest[best_id] == 0) break;  // a rounding corner: no new distinct centre
      centres.push_back(best_id);
      closest.swap(best);
    }
    return centres;
  }

  // Each point wholly to its nearest centre, then the M step; the weights are then uniform.
  void initialise(const std::vector<int>& centres, GaussianMixture& gmm) {
    const int p = static_cast<int>(centres.size());
    resp_.setZero(points(), p);
    for (int i = 0; i < points(); ++i) {
      int nearest = 0;
      double nearest_distance = std::numeric_limits<double>::infinity();
      for (int k = 0; k < p; ++k) {
        const double d = (x_.col(i) - x_.col(centres[k])).squaredNorm();
        if (d < nearest_distance) {
          nearest_distance = d;
          nearest = k;
        }
      }
      resp_(i, nearest) = 1.0;
    }
    log_resp_.resize(points(), p);
    log_norm_.resize(points());
    gmm.weights.assign(p, 0.0);
    gmm.means.assign(p, VectorXd::Zero(x_.rows()));
    gmm.covariances.assign(p, MatrixXd::Zero(x_.rows(), x_.rows()));
    m_step(gmm);
    std::fill(gmm.weights.begin(), gmm.weights.end(), 1.0 / p);
  }

  // log_resp_ and log_norm_ from the parameters; returns the mean log-likelihood per point.
  double e_step(const GaussianMixture& gmm) {
    factor_covariances(gmm.covariances, factors_, "gaussian mixture fit");
    for (int k = 0; k < gmm.components(); ++k) {
      diff_ = x_.colwise() - gmm.means[k];
      log_gaussian_columns(factors_[k], diff_, log_resp_.col(k));
      log_resp_.col(k).array() += std::log(gmm.weights[k]);
    }
    for (int i = 0; i < points(); ++i) {
      log_norm_[i] = log_sum_exp(log_resp_.row(i));
      log_resp_.row(i).array() -= log_norm_[i];
    }
    return log_norm_.mean();
  }

  // Weights, means and covariances (with reg_covar) from the responsibilities in resp_.
  void m_step(GaussianMixture& gmm) {
    double total = 0.0;
    for (int k = 0; k < gmm.components(); ++k) {
      const double nk = std::max(resp_.col(k).sum(), kMinResponsibility);
      gmm.weights[k] = nk;
      total += nk;
      VectorXd& mean = gmm.means[k];
      mean.noalias() = x_ * resp_.col(k);
      mean /= nk;
      diff_ = x_.colwise() - mean;
      weighted_ = diff_.array().rowwise() * resp_.col(k).transpose().array();
      MatrixXd& covariance = gmm.covariances[k];
      covariance.noalias() = weighted_ * diff_.transpose();
      covariance /= nk;
      covariance.triangularView<Eigen::StrictlyUpper>() = covariance.transpose();
      covariance.diagonal().array() += options_.reg_covar;
    }
    for (double& w : gmm.weights) w /= total;
  }

  void responsibilities_from_log() { resp_ = log_resp_.array().exp(); }

 private:
  const GaussianMixtureOptions& options_;
  MatrixXd x_;         // D x N
  MatrixXd diff_;      // D x N
  MatrixXd weighted_;  // D x N
  MatrixXd resp_;      // N x P
  MatrixXd log_resp_;  // N x P
  VectorXd log_norm_;  // N
  std::vector<Eigen::LLT<MatrixXd>> factors_;
};

void check_points(const std::vector<VectorXd>& points) {
  const std::string source = "gaussian mixture fit";
  if (points.empty()) fail(source, "needs at least one point, got none");
  const auto d = points.front().size();
  if (d == 0) fail(source, "points need at least one coordinate, point 0 has none");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != d) {
      std::string what = "all points need the same dimension: point 0 has ";
      what.append(std::to_string(d)).append(" coordinates, point ").append(std::to_string(i));
      what.append(" has ").append(std::to_string(points[i].size()));
      fail(source, what);
    }
    if (!points[i].allFinite()) {
      std::string what = "point ";
      what.append(std::to_string(i)).append(" has a non-finite coordinate");
      fail(source, what);
    }
  }
}

}  // namespace

void GaussianMixtureOptions::validate(const std::string& source) const {
  if (components < 1) {
    fail(source, std::string("components must be >= 1, got ").append(std::to_string(components)));
  }
  if (!std::isfinite(reg_covar) || reg_covar < 0) {
    fail(
        source,
        std::string("reg_covar must be a finite number >= 0, got ").append(number_text(reg_covar)));
  }
  if (max_iterations < 1) {
    fail(source,
         std::string("max_iterations must be >= 1, got ").append(std::to_string(max_iterations)));
  }
  if (!(tolerance > 0)) {  // NaN too
    fail(source, std::string("tolerance must be > 0, got ").append(number_text(tolerance)));
  }
}

double GaussianMixture::log_density(const VectorXd& x) const {
  GS_CHECK(components() > 0, "log_density of an empty mixture");
  GS_CHECK(x.size() == dimension(), "log_density: point and mixture dimensions differ");
  std::vector<Eigen::LLT<MatrixXd>> factors;
  factor_covariances(covariances, factors, nullptr);
  VectorXd terms(components());
  MatrixXd diff(x.size(), 1);
  for (int k = 0; k < components(); ++k) {
    diff.col(0) = x - means[k];
    Eigen::Matrix<double, 1, 1> value;
    log_gaussian_columns(factors[k], diff, value);
    terms[k] = std::log(weights[k]) + value(0);
  }
  return log_sum_exp(terms);
}

std::vector<VectorXd> GaussianMixture::sample(int n, RandomStream& random) const {
  GS_CHECK(n >= 0, "sample: negative count");
  std::vector<VectorXd> out;
  if (n == 0) return out;
  GS_CHECK(components() > 0, "sample from an empty mixture");
  std::vector<Eigen::LLT<MatrixXd>> factors;
  factor_covariances(covariances, factors, nullptr);
  std::vector<double> cumulative(weights.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < weights.size(); ++k) cumulative[k] = sum += weights[k];
  GS_CHECK(sum > 0, "sample: the weights sum to 0");
  out.reserve(n);
  VectorXd z(dimension());
  for (int s = 0; s < n; ++s) {
    const double r = random.uniform(0.0, sum);
    const auto k = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin(),
        weights.size() - 1);
    for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = random.normal(0.0, 1.0);
    out.emplace_back(means[k] + factors[k].matrixL() * z);
  }
  return out;
}

GaussianMixture fit_gaussian_mixture(const std::vector<VectorXd>& points,
                                     const GaussianMixtureOptions& options, RandomStream& random) {
  options.validate("gaussian mixture");
  check_points(points);
  Em em(points, options);
  GaussianMixture gmm;
  em.initialise(em.kmeans_plusplus(std::min(options.components, em.points()), random), gmm);
  double previous = -std::numeric_limits<double>::infinity();
  while (gmm.iterations < options.max_iterations) {
    const double current = em.e_step(gmm);
    em.responsibilities_from_log();
    em.m_step(gmm);
    ++gmm.iterations;
    if (std::abs(current - previous) < options.tolerance) {
      gmm.converged = true;
      break;
    }
    previous = current;
  }
  // The likelihood of the parameters returned, not of those before the last M step.
  gmm.mean_log_likelihood = em.e_step(gmm);
  return gmm;
}

}  // namespace graspscope::sessions
