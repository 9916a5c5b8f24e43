#include "graspscope/sessions/cem.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace graspscope::sessions {
namespace {

const render::CameraIntrinsics kCamera;  // 640 x 480, fx = fy = 525
const Eigen::Vector2d kPeak(412.0, 287.0);
constexpr double kPeakDepth = 0.68;

// A smooth quality function of the grasp's centre and depth with its one maximum (E = 0.9) at
// kPeak, kPeakDepth.
Quality synthetic_quality(const Grasp2D& g) {
  const double d2 = (g.center - kPeak).squaredNorm() / (2 * 60.0 * 60.0) +
                    std::pow(g.depth - kPeakDepth, 2) / (2 * 0.02 * 0.02);
  Quality q;
  q.expected = 0.9 * std::exp(-d2);
  q.p = {1 - q.expected, q.expected};
  q.most_likely = q.expected > 0.5;
  return q;
}

std::vector<Grasp2D> random_seeds(int n, RandomStream& random) {
  std::vector<Grasp2D> seeds;
  for (int i = 0; i < n; ++i) {
    Grasp2D g;
    g.center = {random.uniform(50, 590), random.uniform(50, 430)};
    g.angle = random.uniform(0, 3.14159);
    g.depth = random.uniform(0.62, 0.74);
    g.width = 0.05;
    seeds.push_back(g);
  }
  return seeds;
}

CemResult run_synthetic(const CemOptions& options, std::uint64_t seed,
                        const std::function<Quality(const Grasp2D&, std::uint64_t)>& quality) {
  RandomStream random(seed);
  const std::vector<Grasp2D> seeds = random_seeds(options.seeds, random);
  std::vector<std::uint64_t> ids(seeds.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
  auto score = [&](const std::vector<Grasp2D>& grasps, const std::vector<std::uint64_t>& gids) {
    std::vector<Quality> q;
    for (std::size_t i = 0; i < grasps.size(); ++i) q.push_back(quality(grasps[i], gids[i]));
    return q;
  };
  auto accept = [](const Grasp2D& g) {
    return g.center.x() >= 0 && g.center.x() < 640 && g.center.y() >= 0 && g.center.y() < 480;
  };
  RandomStream cem_random = random.substream(7);
  return run_cem(seeds, ids, options, kCamera, 0.05, score, accept, cem_random);
}

auto plain(const Grasp2D& g, std::uint64_t) { return synthetic_quality(g); }

TEST(Cem, FindsThePeakOfAKnownQualityFunction) {
  // With 50 samples an iteration the mixture narrows onto the seeds' best region faster than it
  // climbs (the method's known collapse); 200 samples and 15 iterations reach the peak.
  CemOptions options;
  options.samples = 200;
  options.iterations = 15;
  std::vector<double> distances;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const CemResult result = run_synthetic(options, seed, plain);
    const CemCandidate& best = result.best();
    EXPECT_EQ(result.best_iteration, 15u);
    distances.push_back((best.grasp.center - kPeak).norm());
    EXPECT_LT(distances.back(), 30.0) << seed << ": " << best.grasp.center.transpose();
    EXPECT_NEAR(best.grasp.depth, kPeakDepth, 0.015) << seed;
    EXPECT_GT(best.quality.expected, 0.8) << seed;
  }
  std::nth_element(distances.begin(), distances.begin() + 4, distances.end());
  EXPECT_LT(distances[4], 15.0);  // the median run lands within 15 px of the peak
}

TEST(Cem, TheThesisConfigurationClimbs) {
  const CemOptions options;  // 200 seeds, 50 samples, 3 iterations
  auto mean_e = [](const CemIteration& it) {
    double s = 0;
    for (const auto& c : it.candidates) s += c.quality.expected;
    return s / it.candidates.size();
  };
  for (const std::uint64_t seed : {3, 4, 5}) {
    const CemResult result = run_synthetic(options, seed, plain);
    ASSERT_EQ(result.iterations.size(), 4u);
    for (std::size_t i = 1; i < result.iterations.size(); ++i)
      EXPECT_GT(mean_e(result.iterations[i]), mean_e(result.iterations[i - 1]))
          << seed << ": " << i;
    EXPECT_GT(mean_e(result.iterations.back()), 0.4) << seed;
  }
}

TEST(Cem, SnapshotsHaveTheConfiguredSizes) {
  CemOptions options;
  options.seeds = 120;
  options.samples = 40;
  options.iterations = 2;
  const CemResult result = run_synthetic(options, 5, plain);
  ASSERT_EQ(result.iterations.size(), 3u);
  const std::vector<std::size_t> candidates = {120, 40, 40};
  const std::vector<std::size_t> elites = {30, 10};  // ceil(0.25 n)
  const std::vector<int> components = {12, 4};       // ceil(0.4 elites)
  std::uint64_t next_id = 0;
  for (std::size_t i = 0; i < result.iterations.size(); ++i) {
    const CemIteration& it = result.iterations[i];
    EXPECT_EQ(it.index, static_cast<int>(i));
    ASSERT_EQ(it.candidates.size(), candidates[i]);
    for (const auto& c : it.candidates) EXPECT_EQ(c.id, next_id++);  // ids count on
    std::size_t n_elite = 0;
    double least_elite = 1.0, best_other = 0.0;
    for (const auto& c : it.candidates) {
      n_elite += c.elite;
      if (c.elite)
        least_elite = std::min(least_elite, c.quality.expected);
      else
        best_other = std::max(best_other, c.quality.expected);
      EXPECT_DOUBLE_EQ(c.grasp.width, 0.05);
    }
    if (i + 1 < result.iterations.size()) {
      EXPECT_EQ(n_elite, elites[i]);
      EXPECT_GE(least_elite, best_other);  // the elites are the best
      ASSERT_TRUE(it.mixture.has_value());
      EXPECT_EQ(it.mixture->standardised.components(), components[i]);
      EXPECT_EQ(it.mixture->means.size(), static_cast<std::size_t>(components[i]));
      double weights = 0;
      for (double w : it.mixture->standardised.weights) weights += w;
      EXPECT_NEAR(weights, 1.0, 1e-12);
    } else {
      EXPECT_EQ(n_elite, 0u);
      EXPECT_FALSE(it.mixture.has_value());
    }
  }
}

TEST(Cem, MixtureMomentsAreInFeatureUnits) {
  CemOptions options;
  options.iterations = 1;
  options.component_fraction = 0.01;  // one component: its mean is the elites' mean
  const CemResult result = run_synthetic(options, 9, plain);
  const CemIteration& seeds = result.iterations[0];
  Eigen::Matrix<double, 5, 1> mean = Eigen::Matrix<double, 5, 1>::Zero();
  int n = 0;
  for (const auto& c : seeds.candidates) {
    if (!c.elite) continue;
    mean += c.grasp.feature(kCamera);
    ++n;
  }
  mean /= n;
  ASSERT_EQ(seeds.mixture->means.size(), 1u);
  EXPECT_LT((seeds.mixture->means[0] - mean).norm(), 1e-6);
  EXPECT_LT((seeds.mixture->feature_mean - mean).norm(), 1e-9);
}

TEST(Cem, IsDeterministicUnderASeed) {
  const CemOptions options;
  const CemResult a = run_synthetic(options, 11, plain);
  const CemResult b = run_synthetic(options, 11, plain);
  ASSERT_EQ(a.iterations.size(), b.iterations.size());
  for (std::size_t i = 0; i < a.iterations.size(); ++i) {
    ASSERT_EQ(a.iterations[i].candidates.size(), b.iterations[i].candidates.size());
    for (std::size_t j = 0; j < a.iterations[i].candidates.size(); ++j) {
      EXPECT_EQ(a.iterations[i].candidates[j].grasp.center,
                b.iterations[i].candidates[j].grasp.center);
      EXPECT_EQ(a.iterations[i].candidates[j].grasp.depth,
                b.iterations[i].candidates[j].grasp.depth);
    }
  }
  const CemResult c = run_synthetic(options, 12, plain);
  EXPECT_NE(c.iterations[1].candidates[0].grasp.center, a.iterations[1].candidates[0].grasp.center);
}

TEST(Cem, DrawsOffTheMaskAreResampled) {
  // Only the right half of the image is "object": every candidate lands there.
  CemOptions options;
  RandomStream random(2);
  const std::vector<Grasp2D> seeds = random_seeds(options.seeds, random);
  std::vector<std::uint64_t> ids(seeds.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = 1000 + i;
  auto score = [](const std::vector<Grasp2D>& grasps, const std::vector<std::uint64_t>&) {
    std::vector<Quality> q;
    for (const auto& g : grasps) q.push_back(synthetic_quality(g));
    return q;
  };
  auto accept = [](const Grasp2D& g) { return g.center.x() >= 320 && g.center.x() < 640; };
  RandomStream cem_random(4);
  const CemResult r = run_cem(seeds, ids, options, kCamera, 0.05, score, accept, cem_random);
  std::size_t rejected = 0;
  for (std::size_t i = 1; i < r.iterations.size(); ++i) {
    for (const auto& c : r.iterations[i].candidates) EXPECT_GE(c.grasp.center.x(), 320.0);
    EXPECT_EQ(r.iterations[i].candidates.front().id >= 1200, true);
  }
  for (const auto& it : r.iterations) rejected += it.rejected_draws;
  EXPECT_GT(rejected, 0u);  // the mixture's tails reach past x = 320
}

// A mask of a few pixels' width and one draw per candidate: most candidates are not placed, and
// each iteration's shortfall says so from its counts.
TEST(Cem, CandidatesNotPlacedAreAShortfall) {
  CemOptions options;
  options.max_resamples = 1;
  RandomStream random(2);
  const std::vector<Grasp2D> seeds = random_seeds(options.seeds, random);
  std::vector<std::uint64_t> ids(seeds.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
  auto score = [](const std::vector<Grasp2D>& grasps, const std::vector<std::uint64_t>&) {
    std::vector<Quality> q;
    for (const auto& g : grasps) q.push_back(synthetic_quality(g));
    return q;
  };
  auto accept = [](const Grasp2D& g) { return g.center.x() >= 300 && g.center.x() < 340; };
  RandomStream cem_random(4);
  const CemResult r = run_cem(seeds, ids, options, kCamera, 0.05, score, accept, cem_random);
  const std::vector<std::string> lines = cem_shortfalls(r, options);
  std::vector<std::string> expected;
  for (const CemIteration& it : r.iterations) {
    if (it.unplaced == 0) continue;
    // One draw each: every draw rejected is a candidate not placed.
    EXPECT_EQ(it.rejected_draws, it.unplaced);
    EXPECT_EQ(r.iterations[it.index + 1].candidates.size(), 50 - it.unplaced);
    expected.push_back("CEM iteration " + std::to_string(it.index + 1) + ": " +
                       std::to_string(50 - it.unplaced) +
                       " of 50 candidates (cem.samples) placed; the mixture of iteration " +
                       std::to_string(it.index) + " ran dry for " + std::to_string(it.unplaced) +
                       ", each drawn cem.max_resamples = 1 times with its centre off the image or "
                       "the objects' mask (" +
                       std::to_string(it.rejected_draws) + " such draws in all)");
  }
  ASSERT_FALSE(expected.empty()) << "the seeds' mixture reaches past the strip";
  EXPECT_EQ(lines, expected);
  EXPECT_TRUE(cem_shortfalls(run_synthetic(CemOptions{}, 1, plain), CemOptions{}).empty());
}

TEST(Cem, TheOutlierGuardDropsAnIsolatedEliteAndRecordsIt) {
  // Seed 0 sits alone far from the peak with the highest E of all (Figure 5.6b's outlier).
  auto spiked = [](const Grasp2D& g, std::uint64_t id) {
    Quality q = synthetic_quality(g);
    if (id == 0) q.expected = 1.0;
    return q;
  };
  CemOptions options;
  options.iterations = 1;
  const CemResult unguarded = run_synthetic(options, 21, spiked);
  EXPECT_TRUE(unguarded.iterations[0].candidates[0].elite);
  options.outlier_guard.enabled = true;
  options.outlier_guard.radius = 40;
  options.outlier_guard.min_support = 2;
  // Make sure seed 0 is isolated: far from the peak the other elites gather around.
  const CemResult guarded = run_synthetic(options, 21, spiked);
  const CemCandidate& outlier = guarded.iterations[0].candidates[0];
  ASSERT_GT((outlier.grasp.center - kPeak).norm(), 150.0) << "seed 0 is not isolated here";
  EXPECT_FALSE(outlier.elite);
  EXPECT_TRUE(outlier.outlier);
  std::size_t elites = 0;
  for (const auto& c : guarded.iterations[0].candidates) elites += c.elite;
  EXPECT_LT(elites, 50u);
  EXPECT_FALSE(guarded.iterations[0].guard_kept_all);
}

TEST(Cem, ZeroIterationsScoreTheSeedsOnly) {
  CemOptions options;
  options.iterations = 0;
  const CemResult r = run_synthetic(options, 1, plain);
  ASSERT_EQ(r.iterations.size(), 1u);
  EXPECT_FALSE(r.iterations[0].mixture.has_value());
  double best = 0;
  for (const auto& c : r.iterations[0].candidates) best = std::max(best, c.quality.expected);
  EXPECT_EQ(r.best().quality.expected, best);
}

}  // namespace
}  // namespace graspscope::sessions
