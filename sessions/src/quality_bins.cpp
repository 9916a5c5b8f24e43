#include "graspscope/sessions/quality_bins.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "graspscope/core/error.hpp"
#include "graspscope/core/parallel.hpp"
#include "jenks.hpp"

namespace graspscope::sessions {
namespace {

constexpr BinMethod kMethods[] = {BinMethod::kPercentile, BinMethod::kLog, BinMethod::kJenks,
                                  BinMethod::kJenksNormalised, BinMethod::kThreshold};

// The finite values that are not collisions, in the column's order: what classes 1 .. K-1 are
// made of.
std::vector<double> binnable(const MetricColumn& column) {
  std::vector<double> x;
  x.reserve(column.size());
  for (std::size_t i = 0; i < column.size(); ++i)
    if (std::isfinite(column.value(i)) && !column.is_collision(i)) x.push_back(column.value(i));
  return x;
}

std::vector<double> sorted_binnable(const MetricColumn& column) {
  std::vector<double> x = binnable(column);
  sort_values(x);
  return x;
}

// 0, 1 or 2: no finite value, one distinct finite value, or more.
std::size_t distinct_finite_up_to_two(const MetricColumn& column) {
  std::optional<double> first;
  for (std::size_t i = 0; i < column.size(); ++i) {
    const double v = column.value(i);
    if (!std::isfinite(v)) continue;
    if (!first) first = v;
    if (v != *first) return 2;
  }
  return first ? 1 : 0;
}

std::vector<double> percentile_edges(const std::vector<double>& x, int bins) {
  std::vector<double> edges;
  const std::size_t n = x.size();
  for (int k = 1; k < bins; ++k) {
    const std::size_t at = (static_cast<std::size_t>(k) * n + bins - 1) / bins;  // ceil(k n / b)
    if (at < n) edges.push_back(x[at]);
  }
  return edges;
}

std::vector<double> log_edges(const std::vector<double>& x, int bins) {
  const auto first_positive = std::upper_bound(x.begin(), x.end(), 0.0);
  if (first_positive == x.end()) return {};  // nothing to put on a log scale: all in class 1
  const double lo = std::log(*first_positive), hi = std::log(x.back());
  std::vector<double> edges;
  for (int k = 1; k < bins; ++k) edges.push_back(std::exp(lo + (hi - lo) * k / bins));
  return edges;
}

// Distinct values of f(x) for a non-decreasing f (x sorted).
template <typename Transform>
std::size_t distinct(const std::vector<double>& x, Transform f) {
  std::size_t count = 0;
  double last = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = f(x[i]);
    count += i == 0 || t != last;
    last = t;
  }
  return count;
}

// Jenks over f(x) for a non-decreasing f (x the column's binnable values, sorted). Each edge
// lies midway between the largest raw value of one class and the smallest of the next, so that
// labels from the edges equal the partition's exactly. x is freed once the programme's prefix
// sums are built from it, and the raw values beside each break are then selected from the
// column again: the sorted copy, the sums and the programme's row never all share the memory.
template <typename Transform>
std::vector<double> jenks_edges(std::vector<double> x, int bins, Transform f,
                                const MetricColumn& column) {
  std::vector<std::size_t> ranks;  // how many binnable values lie below each break
  {
    const std::size_t distinct_values = distinct(x, f);
    JenksCosts cost(distinct_values, x.empty() ? 0.0 : f(x[x.size() / 2]));
    for (std::size_t i = 0; i < x.size();) {
      const double t = f(x[i]);
      std::size_t end = i + 1;
      while (end < x.size() && f(x[end]) == t) ++end;
      cost.add(t, static_cast<std::uint32_t>(end - i));
      i = end;
    }
    std::vector<double>().swap(x);
    const JenksPartition p = exact_jenks(cost, bins);
    for (std::size_t c = 1; c < p.starts.size(); ++c)
      ranks.push_back(cost.count_before(p.starts[c]));
  }
  std::vector<double> y = binnable(column);
  std::vector<double> edges;
  std::size_t lo = 0;  // y[lo ..] hold the ranks lo .. in some order
  for (std::size_t r : ranks) {
    std::nth_element(y.begin() + lo, y.begin() + r, y.end());
    const double above = y[r];
    const double below = r > lo ? *std::max_element(y.begin() + lo, y.begin() + r) : y[r - 1];
    const double mid = below + (above - below) / 2;
    edges.push_back(mid > below ? mid : above);
    lo = r + 1;
  }
  return edges;
}

}  // namespace

const char* bin_method_name(BinMethod method) {
  switch (method) {
    case BinMethod::kPercentile:
      return "percentile";
    case BinMethod::kLog:
      return "log";
    case BinMethod::kJenks:
      return "jenks";
    case BinMethod::kJenksNormalised:
      return "jenks-normalised";
    case BinMethod::kThreshold:
      return "threshold";
  }
  return "jenks-normalised";
}

BinMethod parse_bin_method(const std::string& text, const std::string& source) {
  for (BinMethod m : kMethods)
    if (text == bin_method_name(m)) return m;
  throw Error(source + ": '" + text +
              "' is not a binning method (percentile, log, jenks, jenks-normalised, threshold)");
}

std::vector<BinMethod> all_bin_methods() { return {std::begin(kMethods), std::end(kMethods)}; }

void BinOptions::validate(const std::string& source) const {
  if (classes < 2 || classes > 64)
    throw Error(source + ": classes must be between 2 and 64 (class 0 is the collisions)");
  if (!std::isfinite(threshold)) throw Error(source + ": the threshold must be a finite number");
  if (!std::isfinite(clip_sigma) || clip_sigma <= 0)
    throw Error(source + ": the clip must be a positive number of standard deviations");
}

Binning bin_metric(const MetricColumn& column, const BinOptions& options,
                   const std::string& source) {
  options.validate(source);
  Binning b;
  b.method = options.method;
  b.classes = options.method == BinMethod::kThreshold ? 2 : options.classes;
  const int bins = b.classes - 1;  // classes 1 .. K-1
  const auto identity = [](double v) { return v; };
  // How many classes the values can fill: the threshold splits every finite value, the other
  // methods the binnable ones beside class 0. The sorted copy of the binnable values lives only
  // as long as its method needs it.
  std::size_t possible = 0;
  switch (options.method) {
    case BinMethod::kPercentile:
    case BinMethod::kLog: {
      const std::vector<double> x = sorted_binnable(column);
      possible = 1 + distinct(x, identity);
      b.edges =
          options.method == BinMethod::kPercentile ? percentile_edges(x, bins) : log_edges(x, bins);
      break;
    }
    case BinMethod::kJenks: {
      std::vector<double> x = sorted_binnable(column);
      possible = 1 + distinct(x, identity);
      b.edges = jenks_edges(std::move(x), bins, identity, column);
      break;
    }
    case BinMethod::kJenksNormalised: {
      std::vector<double> x = sorted_binnable(column);
      double mean = 0.0, var = 0.0;
      for (double v : x) mean += v;
      mean /= std::max<std::size_t>(x.size(), 1);
      for (double v : x) var += (v - mean) * (v - mean);
      const double sigma = std::sqrt(var / std::max<std::size_t>(x.size(), 1));
      const double clip = options.clip_sigma;
      const auto z = [&](double v) {
        return sigma > 0 ? std::clamp((v - mean) / sigma, -clip, clip) : 0.0;
      };
      // Clipping merges the values beyond the clip: Jenks sees fewer distinct values.
      possible = 1 + distinct(x, z);
      b.edges = jenks_edges(std::move(x), bins, z, column);
      break;
    }
    case BinMethod::kThreshold:
      b.edges = {options.threshold};
      possible = distinct_finite_up_to_two(column);  // of 2 classes
      break;
  }

  // Per-class counts, means and sums of squares over the finite values, on all cores: each
  // chunk of the column sums on its own and the chunks add up in their order, so the numbers are
  // the same whatever the number of threads.
  const std::size_t k = static_cast<std::size_t>(b.classes);
  const std::size_t n_values = column.size();
  constexpr std::size_t kChunk = std::size_t{1} << 16;
  const std::size_t chunks = (n_values + kChunk - 1) / kChunk;
  auto over_chunks = [&](const std::function<void(std::size_t, std::size_t, std::size_t)>& body) {
    parallel_for(chunks,
                 [&](std::size_t c) { body(c, c * kChunk, std::min(n_values, (c + 1) * kChunk)); });
  };
  std::vector<std::int8_t> labels(n_values);  // at most 64 classes
  std::vector<std::vector<double>> chunk_sum(chunks, std::vector<double>(k, 0.0));
  std::vector<std::vector<std::size_t>> chunk_count(chunks, std::vector<std::size_t>(k, 0));
  over_chunks([&](std::size_t c, std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i) {
      labels[i] = static_cast<std::int8_t>(b.label_of(column.value(i), column.is_collision(i)));
      if (labels[i] < 0) continue;
      ++chunk_count[c][labels[i]];
      chunk_sum[c][labels[i]] += column.value(i);
    }
  });
  std::vector<double> sum(k, 0.0);
  b.counts.assign(k, 0);
  for (std::size_t c = 0; c < chunks; ++c)
    for (std::size_t label = 0; label < k; ++label) {
      b.counts[label] += chunk_count[c][label];
      sum[label] += chunk_sum[c][label];
    }
  std::size_t finite = 0;
  for (std::size_t count : b.counts) finite += count;
  b.nonfinite = n_values - finite;
  if (finite == 0) throw Error(source + ": no finite metric values to bin");
  b.means.assign(k, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t c = 0; c < k; ++c)
    if (b.counts[c] > 0) b.means[c] = sum[c] / static_cast<double>(b.counts[c]);
  // GVF = 1 - SDCM / SDAM over the values the method split: classes >= 1, or every finite
  // value for the threshold.
  const std::size_t first = options.method == BinMethod::kThreshold ? 0 : 1;
  double total = 0.0, n = 0.0;
  for (std::size_t c = first; c < k; ++c) {
    total += sum[c];
    n += static_cast<double>(b.counts[c]);
  }
  const double grand = n > 0 ? total / n : 0.0;
  std::vector<double> chunk_sdam(chunks, 0.0);
  over_chunks([&](std::size_t c, std::size_t from, std::size_t to) {
    std::fill(chunk_sum[c].begin(), chunk_sum[c].end(), 0.0);  // now the sums of squares
    for (std::size_t i = from; i < to; ++i) {
      if (labels[i] < 0) continue;
      const double d = column.value(i) - b.means[labels[i]];
      chunk_sum[c][labels[i]] += d * d;
      if (labels[i] >= static_cast<int>(first)) {
        const double g = column.value(i) - grand;
        chunk_sdam[c] += g * g;
      }
    }
  });
  b.within_ss.assign(k, 0.0);
  double sdam = 0.0;
  for (std::size_t c = 0; c < chunks; ++c) {
    for (std::size_t label = 0; label < k; ++label) b.within_ss[label] += chunk_sum[c][label];
    sdam += chunk_sdam[c];
  }
  double within = 0.0;
  for (std::size_t c = first; c < k; ++c) within += b.within_ss[c];
  b.gvf = sdam > 0 ? 1.0 - within / sdam : 1.0;
  b.class_values = class_values(b.classes);

  b.classes_possible = static_cast<int>(std::min<std::size_t>(possible, k));
  if (b.classes_possible < b.classes)
    b.warnings.push_back(
        source + ": " + bin_method_name(b.method) + " asked for " + std::to_string(b.classes) +
        " classes, but the values can fill only " + std::to_string(b.classes_possible) + " (" +
        (options.method == BinMethod::kThreshold
             ? std::to_string(possible) + " distinct finite values"
             : "class 0 and " + std::to_string(possible - 1) + " distinct values" +
                   (options.method == BinMethod::kJenksNormalised ? " after clipping" : "")) +
        "); the other classes are empty");
  return b;
}

std::vector<std::int32_t> label_values(const Binning& binning, const MetricColumn& column) {
  std::vector<std::int32_t> labels(column.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    labels[i] = binning.label_of(column.value(i), column.is_collision(i));
  return labels;
}

namespace {

// How many of the binnable values x (sorted) two binnings label differently. Only they can
// differ (collisions are class 0 in both, non-finite values -1), and labels are steps between
// the edges: between neighbouring edges of either binning both labels are constant, so each
// such run of x is counted whole or not at all.
std::size_t relabelled(const std::vector<double>& x, const Binning& a, const Binning& b) {
  std::vector<double> steps(a.edges);
  steps.insert(steps.end(), b.edges.begin(), b.edges.end());
  std::sort(steps.begin(), steps.end());
  // Edges belong to the class above (value >= edge), the threshold's to the class below.
  const bool above = a.method != BinMethod::kThreshold;
  const auto cut = [&](double e) {
    return static_cast<std::size_t>((above ? std::lower_bound(x.begin(), x.end(), e)
                                           : std::upper_bound(x.begin(), x.end(), e)) -
                                    x.begin());
  };
  std::size_t changed = 0, first = 0;
  for (std::size_t k = 0; k <= steps.size(); ++k) {
    const std::size_t end = k < steps.size() ? cut(steps[k]) : x.size();
    if (end > first && a.label_of(x[first], false) != b.label_of(x[first], false))
      changed += end - first;
    first = std::max(first, end);
  }
  return changed;
}

}  // namespace

EdgeStability edge_stability(const MetricColumn& column, const BinOptions& options,
                             const Binning& binning, RandomStream& random, int bootstraps,
                             std::size_t sample_size, double tolerance) {
  EdgeStability s;
  s.tolerance = tolerance;
  s.bootstraps = bootstraps;
  const std::vector<double> x = sorted_binnable(column);
  if (!x.empty() && !binning.edges.empty()) {
    const double reach = tolerance * (x.back() - x.front());
    std::size_t near = 0;
    for (double v : x) {
      const auto e = std::lower_bound(binning.edges.begin(), binning.edges.end(), v - reach);
      near += e != binning.edges.end() && *e <= v + reach;
    }
    s.share_near_edges = static_cast<double>(near) / static_cast<double>(x.size());
  }
  const std::size_t n = column.size();
  std::size_t finite_count = 0;
  for (std::size_t i = 0; i < n; ++i) finite_count += std::isfinite(column.value(i));
  if (finite_count == 0 || bootstraps <= 0) return s;
  // The k-th finite value is value k unless some are not finite (4 bytes a value then).
  std::vector<std::uint32_t> finite;
  if (finite_count < n) {
    GS_CHECK(n < std::numeric_limits<std::uint32_t>::max(), "fewer than 2^32 values");
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(column.value(i))) finite.push_back(static_cast<std::uint32_t>(i));
  }
  const auto finite_value = [&](std::size_t k) { return finite.empty() ? k : finite[k]; };
  s.sample_size = std::min(sample_size, finite_count);
  std::uniform_int_distribution<std::size_t> pick(0, finite_count - 1);
  std::vector<double> values(s.sample_size);
  std::vector<std::uint8_t> collided(s.sample_size);
  double total = 0.0;
  for (int b = 0; b < bootstraps; ++b) {
    for (std::size_t j = 0; j < s.sample_size; ++j) {
      const std::size_t i = finite_value(pick(random.engine()));
      values[j] = column.value(i);
      collided[j] = column.is_collision(i);
    }
    const Binning resampled = bin_metric({values, collided}, options, "bootstrap resample");
    const double share =
        static_cast<double>(relabelled(x, binning, resampled)) / static_cast<double>(finite_count);
    total += share;
    s.label_change_max = std::max(s.label_change_max, share);
  }
  s.label_change = total / bootstraps;
  return s;
}

}  // namespace graspscope::sessions
