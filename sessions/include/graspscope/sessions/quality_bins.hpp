// Binning a grasp metric (robust epsilon) into K quality classes (thesis 3.3.2, 4.4): class 0
// holds the collisions (given flags, or metric == 0 as Dex-Net stores them), classes 1 .. K-1
// the other values, split by percentile (equal counts), log scale, exact Jenks natural breaks,
// normalised Jenks (z-scored, clipped at +-3 sigma, then exact Jenks: the thesis's best), or a
// threshold (two classes: metric > T, strict as gqcnn trains). Non-finite values are counted
// and labelled -1. Edges are in metric units: a value v of class >= 1 is in class
// 1 + (the number of edges <= v). Jenks edges lie midway between neighbouring classes;
// percentile edges are the quantile values; log edges are geometric between the smallest and
// largest positive values.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "graspscope/core/random_stream.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp_quality.hpp"
#include "graspscope/sessions/metric_values.hpp"

namespace graspscope::sessions {

enum class BinMethod { kPercentile, kLog, kJenks, kJenksNormalised, kThreshold };
// "percentile", "log", "jenks", ...
GRASPSCOPE_SESSIONS_API const char* bin_method_name(BinMethod method);
GRASPSCOPE_SESSIONS_API BinMethod parse_bin_method(const std::string& text,
                                                   const std::string& source);
GRASPSCOPE_SESSIONS_API std::vector<BinMethod> all_bin_methods();

struct GRASPSCOPE_SESSIONS_API BinOptions {
  BinMethod method = BinMethod::kJenksNormalised;
  int classes = kQualityClasses;  // K, with class 0; the threshold method always gives 2
  double threshold = 0.002;       // Dex-Net's success threshold
  double clip_sigma = 3.0;        // normalised Jenks
  void validate(const std::string& source) const;
};

// The metric values, as doubles or as float32 values, and their collision flags (empty:
// metric == 0 is a collision).
class MetricColumn {
 public:
  MetricColumn(std::span<const double> values, std::span<const std::uint8_t> collided)
      : doubles_(values), size_(values.size()), collided_(collided) {}
  MetricColumn(std::span<const float> values, std::span<const std::uint8_t> collided)
      : floats_(values), float32_(true), size_(values.size()), collided_(collided) {}
  MetricColumn(const MetricValues& values, std::span<const std::uint8_t> collided)
      : floats_(values.floats()),
        doubles_(values.doubles()),
        float32_(values.is_float32()),
        size_(values.size()),
        collided_(collided) {}

  std::size_t size() const { return size_; }
  double value(std::size_t i) const { return float32_ ? floats_[i] : doubles_[i]; }
  bool is_collision(std::size_t i) const {
    return collided_.empty() ? value(i) == 0.0 : collided_[i] != 0;
  }

 private:
  std::span<const float> floats_;
  std::span<const double> doubles_;
  bool float32_ = false;
  std::size_t size_ = 0;
  std::span<const std::uint8_t> collided_;
};

struct GRASPSCOPE_SESSIONS_API Binning {
  BinMethod method = BinMethod::kJenksNormalised;
  int classes = 0;
  std::vector<double> edges;         // classes - 2 ascending edges (threshold: {T}, open)
  std::vector<std::size_t> counts;   // per class, class 0 the collisions
  std::vector<double> means;         // per class, NaN for an empty class
  std::vector<double> within_ss;     // per class
  double gvf = 0.0;                  // goodness of variance fit over classes >= 1 (or all)
  std::vector<double> class_values;  // z_k = k / (K - 1)
  std::size_t nonfinite = 0;
  // How many of the classes the values can fill, at most classes: 1 (the collisions) + the
  // distinct binned values (normalised Jenks: distinct clipped z-scores); threshold: the distinct
  // finite values, at most 2. Fewer than classes leaves classes empty, and warns.
  int classes_possible = 0;
  std::vector<std::string> warnings;  // e.g. more classes asked than possible

  // -1 for a non-finite value.
  int label_of(double value, bool collided) const {
    if (!std::isfinite(value)) return -1;
    if (method == BinMethod::kThreshold) return !collided && value > edges[0] ? 1 : 0;
    if (collided) return 0;
    return 1 +
           static_cast<int>(std::upper_bound(edges.begin(), edges.end(), value) - edges.begin());
  }
};

// Error naming source when there are no finite values to bin.
GRASPSCOPE_SESSIONS_API Binning bin_metric(const MetricColumn& column, const BinOptions& options,
                                           const std::string& source);
GRASPSCOPE_SESSIONS_API std::vector<std::int32_t> label_values(const Binning& binning,
                                                               const MetricColumn& column);

// How fragile the edges are (thesis Figure 4.7): the share of binned values within tolerance
// (relative to the binned values' range) of an edge, and the share of labels that change when
// the edges are recomputed on bootstrap resamples (of at most sample_size values each, drawn
// with replacement from the finite values).
struct EdgeStability {
  double tolerance = 0.01;
  double share_near_edges = 0.0;
  int bootstraps = 0;
  std::size_t sample_size = 0;
  double label_change = 0.0;  // mean over the resamples
  double label_change_max = 0.0;
};
GRASPSCOPE_SESSIONS_API EdgeStability edge_stability(const MetricColumn& column,
                                                     const BinOptions& options,
                                                     const Binning& binning, RandomStream& random,
                                                     int bootstraps = 10,
                                                     std::size_t sample_size = 200000,
                                                     double tolerance = 0.01);

}  // namespace graspscope::sessions
