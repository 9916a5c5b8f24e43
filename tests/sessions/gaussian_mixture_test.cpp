// Gaussian mixture EM against known mixtures, closed forms, a hand-computed EM step and
// scikit-learn / scipy run from the test; sampling against the mixture's moments.
#include "graspscope/sessions/gaussian_mixture.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Truth {
  std::vector<double> weights;
  std::vector<VectorXd> means;
  std::vector<MatrixXd> covariances;
};

struct Draw {
  std::vector<VectorXd> points;
  std::vector<int> labels;
};

// n points from the truth with the standard library alone (no graspscope code).
Draw draw(const Truth& truth, int n, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::discrete_distribution<int> pick(truth.weights.begin(), truth.weights.end());
  std::normal_distribution<double> normal(0.0, 1.0);
  Draw out;
  for (int i = 0; i < n; ++i) {
    const int k = pick(engine);
    const MatrixXd l = truth.covariances[k].llt().matrixL();
    VectorXd z(l.rows());
    for (auto j = 0; j < z.size(); ++j) z[j] = normal(engine);
    out.points.push_back(truth.means[k] + l * z);
    out.labels.push_back(k);
  }
  return out;
}

// A random symmetric positive definite matrix with correlations and unequal scales.
MatrixXd random_covariance(int d, std::mt19937_64& engine) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixXd a(d, d);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) a(i, j) = normal(engine);
  return a * a.transpose() / d + 0.2 * MatrixXd::Identity(d, d);
}

VectorXd mean_of(const std::vector<VectorXd>& points) {
  VectorXd m = VectorXd::Zero(points.front().size());
  for (const VectorXd& p : points) m += p;
  return m / static_cast<double>(points.size());
}

// Biased (/N) sample covariance.
MatrixXd covariance_of(const std::vector<VectorXd>& points) {
  const VectorXd m = mean_of(points);
  MatrixXd c = MatrixXd::Zero(m.size(), m.size());
  for (const VectorXd& p : points) c += (p - m) * (p - m).transpose();
  return c / static_cast<double>(points.size());
}

// For each truth, the index of the fitted component with the nearest mean; a bijection.
std::vector<int> match(const GaussianMixture& gmm, const std::vector<VectorXd>& truth_means) {
  std::vector<int> out;
  for (const VectorXd& m : truth_means) {
    int best = 0;
    for (int k = 1; k < gmm.components(); ++k)
      if ((gmm.means[k] - m).norm() < (gmm.means[best] - m).norm()) best = k;
    out.push_back(best);
  }
  std::vector<int> sorted = out;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end()) << "not one-to-one";
  return out;
}

// |a - b| per entry, scaled by sqrt(S_ii S_jj) of the reference s.
double scaled_error(const MatrixXd& a, const MatrixXd& b, const MatrixXd& s) {
  double worst = 0.0;
  for (int i = 0; i < s.rows(); ++i)
    for (int j = 0; j < s.cols(); ++j)
      worst = std::max(worst, std::abs(a(i, j) - b(i, j)) / std::sqrt(s(i, i) * s(j, j)));
  return worst;
}

double mean_error_in_sigmas(const VectorXd& a, const VectorXd& b, const MatrixXd& s) {
  return ((a - b).array() / s.diagonal().array().sqrt()).abs().maxCoeff();
}

void expect_recovers(const Truth& truth, int n, std::uint64_t seed) {
  const Draw data = draw(truth, n, seed);
  GaussianMixtureOptions options;
  options.components = static_cast<int>(truth.weights.size());
  options.reg_covar = 1e-6;
  options.max_iterations = 500;
  options.tolerance = 1e-10;
  RandomStream random(seed);
  const GaussianMixture gmm = fit_gaussian_mixture(data.points, options, random);
  ASSERT_EQ(gmm.components(), options.components);
  EXPECT_TRUE(gmm.converged);
  double weight_sum = 0.0;
  for (double w : gmm.weights) weight_sum += w;
  EXPECT_NEAR(weight_sum, 1.0, 1e-12);
  const std::vector<int> m = match(gmm, truth.means);
  for (std::size_t k = 0; k < truth.weights.size(); ++k) {
    SCOPED_TRACE("component " + std::to_string(k));
    const int j = m[k];
    const MatrixXd& s = truth.covariances[k];
    // Against the truth, within sampling error.
    EXPECT_NEAR(gmm.weights[j], truth.weights[k], 0.03);
    EXPECT_LT(mean_error_in_sigmas(gmm.means[j], truth.means[k], s), 0.1);
    EXPECT_LT(scaled_error(gmm.covariances[j], s, s), 0.1);
    // The clusters barely overlap, so EM's estimates are the labelled clusters' statistics
    // (biased covariance plus reg_covar) to rounding.
    std::vector<VectorXd> cluster;
    for (int i = 0; i < n; ++i)
      if (data.labels[i] == static_cast<int>(k)) cluster.push_back(data.points[i]);
    const MatrixXd regularised =
        covariance_of(cluster) + options.reg_covar * MatrixXd::Identity(s.rows(), s.cols());
    EXPECT_NEAR(gmm.weights[j], static_cast<double>(cluster.size()) / n, 1e-9);
    EXPECT_LT(mean_error_in_sigmas(gmm.means[j], mean_of(cluster), s), 1e-9);
    EXPECT_LT(scaled_error(gmm.covariances[j], regularised, s), 1e-9);
  }
}

TEST(GaussianMixture, RecoversKnownMixtureIn2D) {
  Truth t;
  t.weights = {0.2, 0.5, 0.3};
  t.means = {VectorXd::Zero(2), (VectorXd(2) << 12, 1).finished(),
             (VectorXd(2) << 3, -11).finished()};
  t.covariances = {(MatrixXd(2, 2) << 2.0, 1.2, 1.2, 1.0).finished(),
                   (MatrixXd(2, 2) << 0.5, -0.3, -0.3, 1.5).finished(),
                   (MatrixXd(2, 2) << 1.0, 0.0, 0.0, 0.25).finished()};
  expect_recovers(t, 10000, 11);
}

TEST(GaussianMixture, RecoversKnownMixtureIn5D) {
  std::mt19937_64 engine(3);
  Truth t;
  t.weights = {0.35, 0.25, 0.4};
  for (int k = 0; k < 3; ++k) {
    VectorXd m = VectorXd::Zero(5);
    m[k] = 15.0;
    m[4] = -5.0 * k;
    t.means.push_back(m);
    t.covariances.push_back(random_covariance(5, engine));
  }
  expect_recovers(t, 10000, 12);
}

TEST(GaussianMixture, OneComponentIsBiasedSampleCovariancePlusRegCovar) {
  std::mt19937_64 engine(8);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<VectorXd> points;
  for (int i = 0; i < 37; ++i)
    points.push_back((VectorXd(3) << normal(engine), 2 * normal(engine) + 1, 0.1 * i).finished());
  for (double reg : {0.0, 1e-3, 0.5}) {
    GaussianMixtureOptions options;
    options.reg_covar = reg;
    RandomStream random(1);
    const GaussianMixture gmm = fit_gaussian_mixture(points, options, random);
    ASSERT_EQ(gmm.components(), 1);
    EXPECT_DOUBLE_EQ(gmm.weights[0], 1.0);
    EXPECT_LT((gmm.means[0] - mean_of(points)).norm(), 1e-12);
    const MatrixXd expected = covariance_of(points) + reg * MatrixXd::Identity(3, 3);
    EXPECT_LT((gmm.covariances[0] - expected).cwiseAbs().maxCoeff(), 1e-9) << "reg " << reg;
    EXPECT_EQ(gmm.covariances[0], gmm.covariances[0].transpose());
    // One component is done in one step; the second E step sees no change.
    EXPECT_TRUE(gmm.converged);
    EXPECT_EQ(gmm.iterations, 2);
    // The Gaussian log-likelihood at its own moments: -(D log 2 pi + log det S + D) / 2.
    if (reg == 0.0) {
      const double closed =
          -0.5 * (3 * std::log(2 * std::numbers::pi) + std::log(expected.determinant()) + 3);
      EXPECT_NEAR(gmm.mean_log_likelihood, closed, 1e-10);
    }
  }
}

// Points {0, 0, 0, 1} in 1-D with two components: whatever the seed, k-means++ takes both
// distinct values, so one EM iteration from that start can be worked out by hand.
TEST(GaussianMixture, FirstIterationStartsFromHardClustersAndUniformWeights) {
  const std::vector<VectorXd> points({VectorXd::Constant(1, 0.0), VectorXd::Constant(1, 0.0),
                                      VectorXd::Constant(1, 0.0), VectorXd::Constant(1, 1.0)});
  GaussianMixtureOptions options;
  options.components = 2;
  options.reg_covar = 1.0;
  options.max_iterations = 1;
  // Start: means 0 and 1, variances 0 + reg = 1, weights 1/2 (not the hard shares 3/4, 1/4).
  const auto density = [](double x, double m, double v) {
    return std::exp(-0.5 * (x - m) * (x - m) / v) / std::sqrt(2 * std::numbers::pi * v);
  };
  const std::vector<double> x{0, 0, 0, 1};
  std::vector<double> r0;  // responsibility of the component that starts at 0
  for (double xi : x) {
    const double a = 0.5 * density(xi, 0, 1), b = 0.5 * density(xi, 1, 1);
    r0.push_back(a / (a + b));
  }
  double n0 = 0, s0 = 0, s1 = 0;
  for (int i = 0; i < 4; ++i) {
    n0 += r0[i];
    s0 += r0[i] * x[i];
    s1 += (1 - r0[i]) * x[i];
  }
  const double n1 = 4 - n0, m0 = s0 / n0, m1 = s1 / n1;
  double v0 = 0, v1 = 0;
  for (int i = 0; i < 4; ++i) {
    v0 += r0[i] * (x[i] - m0) * (x[i] - m0);
    v1 += (1 - r0[i]) * (x[i] - m1) * (x[i] - m1);
  }
  v0 = v0 / n0 + 1.0;
  v1 = v1 / n1 + 1.0;
  double log_likelihood = 0;
  for (double xi : x)
    log_likelihood += std::log(n0 / 4 * density(xi, m0, v0) + n1 / 4 * density(xi, m1, v1));
  log_likelihood /= 4;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomStream random(seed);
    const GaussianMixture gmm = fit_gaussian_mixture(points, options, random);
    ASSERT_EQ(gmm.components(), 2);
    EXPECT_EQ(gmm.iterations, 1);
    EXPECT_FALSE(gmm.converged);
    const int a = gmm.means[0][0] < gmm.means[1][0] ? 0 : 1, b = 1 - a;
    EXPECT_NEAR(gmm.weights[a], n0 / 4, 1e-14);
    EXPECT_NEAR(gmm.weights[b], n1 / 4, 1e-14);
    EXPECT_NEAR(gmm.means[a][0], m0, 1e-14);
    EXPECT_NEAR(gmm.means[b][0], m1, 1e-14);
    EXPECT_NEAR(gmm.covariances[a](0, 0), v0, 1e-14);
    EXPECT_NEAR(gmm.covariances[b](0, 0), v1, 1e-14);
    EXPECT_NEAR(gmm.mean_log_likelihood, log_likelihood, 1e-14);
  }
}

// Tight clusters of very different sizes: seeding in proportion to squared distance puts one
// centre in each, where uniform seeding would mostly miss the small ones.
TEST(GaussianMixture, KMeansPlusPlusSeedsEveryCluster) {
  std::mt19937_64 engine(2);
  std::normal_distribution<double> normal(0.0, 0.01);
  const std::vector<int> sizes{200, 50, 10, 4, 2};
  std::vector<VectorXd> centres, points;
  for (std::size_t c = 0; c < sizes.size(); ++c) {
    centres.push_back((VectorXd(2) << 10.0 * c, 5.0 * (c % 2)).finished());
    for (int i = 0; i < sizes[c]; ++i)
      points.push_back(centres.back() + (VectorXd(2) << normal(engine), normal(engine)).finished());
  }
  GaussianMixtureOptions options;
  options.components = 5;
  options.max_iterations = 1;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    RandomStream random(seed);
    const GaussianMixture gmm = fit_gaussian_mixture(points, options, random);
    ASSERT_EQ(gmm.components(), 5);
    const std::vector<int> m = match(gmm, centres);
    for (std::size_t c = 0; c < centres.size(); ++c)
      EXPECT_LT((gmm.means[m[c]] - centres[c]).norm(), 0.05) << "seed " << seed << " cluster " << c;
  }
}

TEST(GaussianMixture, LogDensityMatchesClosedForm) {
  GaussianMixture gmm;
  gmm.weights = {0.3, 0.7};
  gmm.means = {(VectorXd(2) << 1, 2).finished(), (VectorXd(2) << -1, 0.5).finished()};
  gmm.covariances = {(MatrixXd(2, 2) << 2, 0.6, 0.6, 1).finished(),
                     (MatrixXd(2, 2) << 0.3, -0.1, -0.1, 0.4).finished()};
  for (const VectorXd& x :
       std::vector<VectorXd>{VectorXd::Zero(2), (VectorXd(2) << 3, -2).finished(),
                             (VectorXd(2) << -1, 0.5).finished()}) {
    double p = 0;
    for (int k = 0; k < 2; ++k) {
      const VectorXd d = x - gmm.means[k];
      const MatrixXd& s = gmm.covariances[k];
      p += gmm.weights[k] * std::exp(-0.5 * d.dot(s.inverse() * d)) /
           (2 * std::numbers::pi * std::sqrt(s.determinant()));
    }
    EXPECT_NEAR(gmm.log_density(x), std::log(p), 1e-12);
  }
  // Far out, where the densities underflow, log-sum-exp still gives the dominant term.
  const VectorXd far = (VectorXd(2) << 400, 0).finished();
  double best = -INFINITY;
  for (int k = 0; k < 2; ++k) {
    const VectorXd d = far - gmm.means[k];
    const MatrixXd& s = gmm.covariances[k];
    best = std::max(best, std::log(gmm.weights[k]) - 0.5 * d.dot(s.inverse() * d) -
                              std::log(2 * std::numbers::pi * std::sqrt(s.determinant())));
  }
  EXPECT_TRUE(std::isfinite(gmm.log_density(far)));
  EXPECT_NEAR(gmm.log_density(far), best, 1e-9 * std::abs(best));
}

std::string text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

TEST(GaussianMixture, MatchesScikitLearnAndScipy) {
  if (testing::run_python("import sklearn, scipy").exit_code != 0)
    GTEST_SKIP() << "python3 scikit-learn or scipy is missing";
  // Three clusters in 3-D, about 4 sigma apart: the optimum is unique but not trivial.
  std::mt19937_64 engine(17);
  Truth t;
  t.weights = {0.3, 0.3, 0.4};
  for (int k = 0; k < 3; ++k) {
    VectorXd m = VectorXd::Zero(3);
    m[k] = 4.0;
    t.means.push_back(m);
    t.covariances.push_back(random_covariance(3, engine));
  }
  const Draw data = draw(t, 600, 17);
  GaussianMixtureOptions options;
  options.components = 3;
  options.reg_covar = 1e-6;
  options.max_iterations = 1000;
  options.tolerance = 1e-10;
  GaussianMixture best;
  best.mean_log_likelihood = -INFINITY;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    RandomStream random(seed);
    GaussianMixture gmm = fit_gaussian_mixture(data.points, options, random);
    if (gmm.mean_log_likelihood > best.mean_log_likelihood) best = std::move(gmm);
  }
  ASSERT_EQ(best.components(), 3);
  // Row-major arrays for numpy.
  const std::size_t n = data.points.size(), d = 3, p = 3;
  std::vector<double> x, w = best.weights, mu, cov, log_density;
  for (const VectorXd& v : data.points) {
    x.insert(x.end(), v.data(), v.data() + d);
    log_density.push_back(best.log_density(v));
  }
  for (std::size_t k = 0; k < p; ++k) {
    mu.insert(mu.end(), best.means[k].data(), best.means[k].data() + d);
    for (std::size_t i = 0; i < d; ++i)
      for (std::size_t j = 0; j < d; ++j) cov.push_back(best.covariances[k](i, j));
  }
  testing::ScratchDir dir;
  write_npy(dir / "x.npy", make_npy(NpyType::kFloat64, {n, d}, x.data()));
  write_npy(dir / "w.npy", make_npy(NpyType::kFloat64, {p}, w.data()));
  write_npy(dir / "mu.npy", make_npy(NpyType::kFloat64, {p, d}, mu.data()));
  write_npy(dir / "cov.npy", make_npy(NpyType::kFloat64, {p, d, d}, cov.data()));
  write_npy(dir / "ld.npy", make_npy(NpyType::kFloat64, {n}, log_density.data()));
  const auto r = testing::run_python(R"(
import sys, numpy as np
from scipy.special import logsumexp
from scipy.stats import multivariate_normal
from sklearn.mixture import GaussianMixture
d = sys.argv[1]
x, w, mu, cov, ld = (np.load(d + '/' + f + '.npy') for f in ('x', 'w', 'mu', 'cov', 'ld'))
gm = GaussianMixture(n_components=3, covariance_type='full', reg_covar=1e-6, tol=1e-10,
                     max_iter=1000, n_init=10, random_state=0).fit(x)
ours = logsumexp([np.log(w[k]) + multivariate_normal(mu[k], cov[k]).logpdf(x)
                  for k in range(len(w))], axis=0)
print(repr(gm.score(x)), repr(ours.mean()), repr(np.abs(ours - ld).max()))
)",
                                     testing::quoted(dir.path()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream fields(r.out);
  double sklearn_score = NAN, scipy_mean = NAN, worst_point = NAN;
  fields >> sklearn_score >> scipy_mean >> worst_point;
  ASSERT_FALSE(fields.fail()) << r.out;
  double ours = 0;
  for (double v : log_density) ours += v;
  ours /= static_cast<double>(n);
  EXPECT_NEAR(ours, scipy_mean, 1e-9);
  EXPECT_LT(worst_point, 1e-9);
  EXPECT_NEAR(best.mean_log_likelihood, ours, 1e-9);
  // The same optimum as scikit-learn's best of ten starts.
  EXPECT_NEAR(best.mean_log_likelihood, sklearn_score, 1e-8)
      << "graspscope " << text(best.mean_log_likelihood) << ", scikit-learn "
      << text(sklearn_score);
}

Truth sampling_truth() {
  Truth t;
  t.weights = {0.2, 0.5, 0.3};
  t.means = {(VectorXd(3) << 0, 0, 0).finished(), (VectorXd(3) << 20, 0, 5).finished(),
             (VectorXd(3) << -5, 20, 0).finished()};
  // Strong correlations and unequal scales, so that L^T z or a wrong factor would show.
  t.covariances = {(MatrixXd(3, 3) << 4, 1.8, 0.5, 1.8, 1, 0.2, 0.5, 0.2, 0.5).finished(),
                   (MatrixXd(3, 3) << 1, -0.7, 0, -0.7, 2, 0.9, 0, 0.9, 3).finished(),
                   (MatrixXd(3, 3) << 0.2, 0, 0.1, 0, 5, -1, 0.1, -1, 1).finished()};
  return t;
}

GaussianMixture as_mixture(const Truth& t) {
  GaussianMixture gmm;
  gmm.weights = t.weights;
  gmm.means = t.means;
  gmm.covariances = t.covariances;
  return gmm;
}

TEST(GaussianMixture, SamplesFollowTheMixture) {
  const Truth t = sampling_truth();
  const GaussianMixture gmm = as_mixture(t);
  RandomStream random(5);
  const int n = 20000;
  const std::vector<VectorXd> samples = gmm.sample(n, random);
  ASSERT_EQ(samples.size(), static_cast<std::size_t>(n));
  // The components are far apart: each sample belongs to the nearest (Mahalanobis) mean.
  std::vector<std::vector<VectorXd>> by_component(3);
  for (const VectorXd& s : samples) {
    int best = 0;
    double best_distance = INFINITY;
    for (int k = 0; k < 3; ++k) {
      const VectorXd d = s - t.means[k];
      const double m = d.dot(t.covariances[k].inverse() * d);
      if (m < best_distance) {
        best_distance = m;
        best = k;
      }
    }
    by_component[best].push_back(s);
  }
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("component " + std::to_string(k));
    const MatrixXd& s = t.covariances[k];
    EXPECT_NEAR(static_cast<double>(by_component[k].size()) / n, t.weights[k], 0.015);
    EXPECT_LT(mean_error_in_sigmas(mean_of(by_component[k]), t.means[k], s), 0.06);
    EXPECT_LT(scaled_error(covariance_of(by_component[k]), s, s), 0.08);
  }
  // The mixture's own moments: sum w mu, and sum w (S + mu mu^T) - m m^T.
  VectorXd m = VectorXd::Zero(3);
  MatrixXd second = MatrixXd::Zero(3, 3);
  for (int k = 0; k < 3; ++k) {
    m += t.weights[k] * t.means[k];
    second += t.weights[k] * (t.covariances[k] + t.means[k] * t.means[k].transpose());
  }
  const MatrixXd total = second - m * m.transpose();
  EXPECT_LT(mean_error_in_sigmas(mean_of(samples), m, total), 0.03);
  EXPECT_LT(scaled_error(covariance_of(samples), total, total), 0.03);
}

TEST(GaussianMixture, SamplingIsDeterministic) {
  const GaussianMixture gmm = as_mixture(sampling_truth());
  RandomStream a(9), b(9), c(10);
  const auto first = gmm.sample(500, a);
  const auto again = gmm.sample(500, b);
  const auto other = gmm.sample(500, c);
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(first[i], again[i]) << i;
  EXPECT_NE(first[0], other[0]);
  EXPECT_TRUE(gmm.sample(0, a).empty());
  // One component with zero weight is never drawn.
  GaussianMixture two = gmm;
  two.weights = {0.0, 1.0, 0.0};
  for (const VectorXd& s : two.sample(200, a)) EXPECT_LT((s - two.means[1]).norm(), 15.0);
}

TEST(GaussianMixture, FitIsDeterministic) {
  // CEM's shape: about 50 points in 5-D, 20 components.
  std::mt19937_64 engine(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<VectorXd> points;
  for (int i = 0; i < 50; ++i) {
    VectorXd v(5);
    for (int j = 0; j < 5; ++j) v[j] = normal(engine) + (i % 4) * 3.0;
    points.push_back(v);
  }
  GaussianMixtureOptions options;
  options.components = 20;
  RandomStream a(21), b(21), c(22);
  const GaussianMixture first = fit_gaussian_mixture(points, options, a);
  const GaussianMixture again = fit_gaussian_mixture(points, options, b);
  const GaussianMixture other = fit_gaussian_mixture(points, options, c);
  ASSERT_EQ(first.components(), 20);
  EXPECT_EQ(first.weights, again.weights);
  EXPECT_EQ(first.means, again.means);
  EXPECT_EQ(first.covariances, again.covariances);
  EXPECT_EQ(first.iterations, again.iterations);
  EXPECT_EQ(first.mean_log_likelihood, again.mean_log_likelihood);
  EXPECT_NE(first.means, other.means);  // the seed matters
  for (const GaussianMixture* g : {&first, &other}) {
    double sum = 0;
    for (double w : g->weights) {
      EXPECT_TRUE(std::isfinite(w) && w > 0);
      sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    double mean = 0;
    for (const VectorXd& p : points) mean += g->log_density(p);
    EXPECT_NEAR(g->mean_log_likelihood, mean / 50, 1e-9);
    for (const MatrixXd& s : g->covariances) {
      EXPECT_TRUE(s.allFinite());
      EXPECT_EQ(s.llt().info(), Eigen::Success);
    }
  }
}

TEST(GaussianMixture, DegenerateInputsStayFinite) {
  GaussianMixtureOptions options;
  options.components = 5;
  options.reg_covar = 0.01;
  const auto check_finite = [](const GaussianMixture& g) {
    for (int k = 0; k < g.components(); ++k) {
      EXPECT_TRUE(std::isfinite(g.weights[k]));
      EXPECT_TRUE(g.means[k].allFinite());
      EXPECT_TRUE(g.covariances[k].allFinite());
    }
    EXPECT_TRUE(std::isfinite(g.mean_log_likelihood));
  };
  const VectorXd a = (VectorXd(3) << 1, -2, 0.5).finished();
  const VectorXd b = (VectorXd(3) << 4, 0, 0).finished();
  {  // One point: its own mean, covariance reg_covar * I.
    RandomStream random(1);
    const GaussianMixture g = fit_gaussian_mixture({a}, options, random);
    ASSERT_EQ(g.components(), 1);
    check_finite(g);
    EXPECT_EQ(g.weights[0], 1.0);
    EXPECT_EQ(g.means[0], a);
    EXPECT_EQ(g.covariances[0], 0.01 * MatrixXd::Identity(3, 3));
    EXPECT_NEAR(g.log_density(a), -1.5 * std::log(2 * std::numbers::pi * 0.01), 1e-12);
    RandomStream sampling(2);
    for (const VectorXd& s : g.sample(10, sampling)) EXPECT_TRUE(s.allFinite());
  }
  {  // Fewer points than components: one component on each.
    RandomStream random(1);
    const std::vector<VectorXd> few{a, b, -a};
    const GaussianMixture g = fit_gaussian_mixture(few, options, random);
    ASSERT_EQ(g.components(), 3);
    check_finite(g);
    for (const VectorXd& p : few) {
      int hits = 0;
      for (int k = 0; k < 3; ++k) {
        if ((g.means[k] - p).norm() < 1e-9) {
          ++hits;
          EXPECT_NEAR(g.weights[k], 1.0 / 3, 1e-9);
          EXPECT_LT((g.covariances[k] - 0.01 * MatrixXd::Identity(3, 3)).norm(), 1e-9);
        }
      }
      EXPECT_EQ(hits, 1);
    }
  }
  {  // All points equal: one component.
    RandomStream random(1);
    const GaussianMixture g = fit_gaussian_mixture(std::vector<VectorXd>(30, a), options, random);
    ASSERT_EQ(g.components(), 1);
    check_finite(g);
    EXPECT_EQ(g.means[0], a);
    EXPECT_EQ(g.covariances[0], 0.01 * MatrixXd::Identity(3, 3));
  }
  {  // Two distinct values, many copies each: two components.
    std::vector<VectorXd> points(20, a);
    points.insert(points.end(), 10, b);
    RandomStream random(3);
    const GaussianMixture g = fit_gaussian_mixture(points, options, random);
    ASSERT_EQ(g.components(), 2);
    check_finite(g);
    const int ia = (g.means[0] - a).norm() < 1e-9 ? 0 : 1;
    EXPECT_LT((g.means[ia] - a).norm(), 1e-9);
    EXPECT_LT((g.means[1 - ia] - b).norm(), 1e-9);
    EXPECT_NEAR(g.weights[ia], 2.0 / 3, 1e-9);
  }
  {  // More components than clusters: collapsing components stay finite.
    std::mt19937_64 engine(6);
    std::normal_distribution<double> normal(0.0, 1e-3);
    std::vector<VectorXd> points;
    for (int i = 0; i < 40; ++i)
      points.push_back((i % 2 ? a : b) + VectorXd::Constant(3, normal(engine)));
    options.components = 20;
    options.reg_covar = 1e-9;
    RandomStream random(4);
    const GaussianMixture g = fit_gaussian_mixture(points, options, random);
    EXPECT_EQ(g.components(), 20);
    check_finite(g);
  }
}

void expect_error(const std::function<void()>& action, const std::string& expected) {
  try {
    action();
    ADD_FAILURE() << "no error, expected '" << expected << "'";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(expected), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(GaussianMixture, BadInputIsAnError) {
  GaussianMixtureOptions options;
  RandomStream random(1);
  const auto fit = [&](const std::vector<VectorXd>& points) {
    return [&, points] { fit_gaussian_mixture(points, options, random); };
  };
  expect_error(fit({}), "gaussian mixture fit: needs at least one point");
  expect_error(fit({VectorXd::Zero(2), VectorXd::Zero(3)}),
               "point 0 has 2 coordinates, point 1 has 3");
  expect_error(fit({VectorXd::Zero(0)}), "at least one coordinate");
  expect_error(fit({VectorXd::Zero(2), (VectorXd(2) << 1, NAN).finished()}),
               "point 1 has a non-finite coordinate");
  expect_error(fit({(VectorXd(2) << INFINITY, 1).finished()}),
               "point 0 has a non-finite coordinate");
  // A lone point with no regularisation has no covariance to speak of.
  options.reg_covar = 0.0;
  expect_error(fit({VectorXd::Zero(2)}), "increase reg_covar");
  options.reg_covar = 0.01;
  options.components = 0;
  expect_error(fit({VectorXd::Zero(2)}), "gaussian mixture: components must be >= 1, got 0");
}

TEST(GaussianMixture, OptionsValidate) {
  const auto with = [](auto change) {
    GaussianMixtureOptions o;
    change(o);
    return [o] { o.validate("session.yaml: cem.gmm"); };
  };
  EXPECT_NO_THROW(GaussianMixtureOptions{}.validate("x"));
  expect_error(with([](auto& o) { o.components = 0; }),
               "session.yaml: cem.gmm: components must be >= 1, got 0");
  expect_error(with([](auto& o) { o.reg_covar = -0.5; }),
               "session.yaml: cem.gmm: reg_covar must be a finite number >= 0, got -0.5");
  expect_error(with([](auto& o) { o.reg_covar = INFINITY; }), "reg_covar must be");
  expect_error(with([](auto& o) { o.reg_covar = NAN; }), "reg_covar must be");
  expect_error(with([](auto& o) { o.max_iterations = 0; }),
               "session.yaml: cem.gmm: max_iterations must be >= 1, got 0");
  expect_error(with([](auto& o) { o.tolerance = 0; }),
               "session.yaml: cem.gmm: tolerance must be > 0, got 0");
  expect_error(with([](auto& o) { o.tolerance = NAN; }), "tolerance must be > 0");
  with([](auto& o) { o.reg_covar = 0; })();  // no regularisation is allowed
}

}  // namespace
}  // namespace graspscope::sessions
