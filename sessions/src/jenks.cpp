#include "jenks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {

void sort_values(std::vector<double>& values) {
  constexpr std::size_t kSmall = 4096;  // below this std::sort wins
  if (values.size() < kSmall) {
    std::sort(values.begin(), values.end());
    return;
  }
  // Order-preserving keys: negative values have all bits flipped, others the sign bit set.
  std::vector<std::uint64_t> keys(values.size()), scratch(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[i], sizeof bits);
    keys[i] = (bits >> 63) ? ~bits : bits | (std::uint64_t{1} << 63);
  }
  constexpr int kBits = 11, kBuckets = 1 << kBits;
  for (int shift = 0; shift < 64; shift += kBits) {
    std::size_t count[kBuckets] = {};
    for (std::uint64_t k : keys) ++count[(k >> shift) & (kBuckets - 1)];
    std::size_t offset = 0;
    for (std::size_t& c : count) {
      const std::size_t n = c;
      c = offset;
      offset += n;
    }
    for (std::uint64_t k : keys) scratch[count[(k >> shift) & (kBuckets - 1)]++] = k;
    keys.swap(scratch);
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::uint64_t k = keys[i];
    const std::uint64_t bits = (k >> 63) ? k & ~(std::uint64_t{1} << 63) : ~k;
    std::memcpy(&values[i], &bits, sizeof bits);
  }
}

WeightedValues collapse_sorted(std::span<const double> sorted) {
  WeightedValues out;
  out.values.reserve(sorted.size());
  out.weights.reserve(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (i > 0 && sorted[i] == sorted[i - 1]) {
      out.weights.back() += 1.0;
    } else {
      out.values.push_back(sorted[i]);
      out.weights.push_back(1.0);
    }
  }
  return out;
}

namespace {

// Weighted sums of squares of contiguous runs from prefix sums of w, w x and w x^2, with x
// shifted by the median for precision (Ckmeans.1d.dp's choice).
class RunCost {
 public:
  explicit RunCost(const WeightedValues& v) {
    const std::size_t m = v.values.size();
    const double shift = v.values[m / 2];
    prefix_.assign(m + 1, Sums{});
    for (std::size_t i = 0; i < m; ++i) {
      const double x = v.values[i] - shift, w = v.weights[i];
      const Sums& p = prefix_[i];
      prefix_[i + 1] = {p.w + w, p.s1 + w * x, p.s2 + w * x * x};
    }
  }
  // Values j .. i inclusive.
  double operator()(std::size_t j, std::size_t i) const {
    const Sums& a = prefix_[j];
    const Sums& b = prefix_[i + 1];
    const double s1 = b.s1 - a.s1;
    const double ssq = (b.s2 - a.s2) - s1 * s1 / (b.w - a.w);
    return ssq > 0.0 ? ssq : 0.0;
  }

 private:
  struct Sums {
    double w = 0.0, s1 = 0.0, s2 = 0.0;  // one cache line or two per lookup, not three
  };
  std::vector<Sums> prefix_;
};

// One row of the programme: for each i in [lo, hi], the best start j of the last class within
// [jlo, jhi], given the previous row's costs.
class RowSolver {
 public:
  RowSolver(const RunCost& cost, const std::vector<double>& previous, std::vector<double>& row,
            std::vector<std::uint32_t>& argmin)
      : cost_(cost), previous_(previous), row_(row), argmin_(argmin) {}

  void solve(std::size_t lo, std::size_t hi, std::size_t jlo, std::size_t jhi) {
    if (lo > hi) return;
    const std::size_t mid = lo + (hi - lo) / 2;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_j = jlo;
    for (std::size_t j = jlo; j <= std::min(mid, jhi); ++j) {
      const double c = previous_[j - 1] + cost_(j, mid);
      if (c < best) best = c, best_j = j;
    }
    row_[mid] = best;
    argmin_[mid] = static_cast<std::uint32_t>(best_j);
    if (mid > lo) solve(lo, mid - 1, jlo, best_j);
    solve(mid + 1, hi, best_j, jhi);
  }

 private:
  const RunCost& cost_;
  const std::vector<double>& previous_;
  std::vector<double>& row_;
  std::vector<std::uint32_t>& argmin_;
};

}  // namespace

JenksPartition exact_jenks(const WeightedValues& v, int k) {
  GS_CHECK(k >= 1, "Jenks needs at least one class");
  GS_CHECK(v.values.size() < std::numeric_limits<std::uint32_t>::max(), "too many values");
  JenksPartition result;
  const std::size_t m = v.values.size();
  if (m == 0) return result;
  const std::size_t classes = std::min<std::size_t>(static_cast<std::size_t>(k), m);
  const RunCost cost(v);

  // Row 0: one class over 0 .. i.
  std::vector<double> previous(m), row(m);
  for (std::size_t i = 0; i < m; ++i) previous[i] = cost(0, i);
  // argmin[q][i]: where the last of q + 1 classes over 0 .. i starts.
  std::vector<std::vector<std::uint32_t>> argmin(classes);
  for (std::size_t q = 1; q < classes; ++q) {
    argmin[q].assign(m, 0);
    // q + 1 classes need at least q + 1 values; the last row needs only i = m - 1.
    const std::size_t lo = q == classes - 1 ? m - 1 : q;
    RowSolver(cost, previous, row, argmin[q]).solve(lo, m - 1, q, m - 1);
    std::swap(previous, row);
  }
  result.within_ss = previous[m - 1];

  result.starts.assign(classes, 0);
  std::size_t end = m - 1;
  for (std::size_t q = classes - 1; q >= 1; --q) {
    result.starts[q] = argmin[q][end];
    end = result.starts[q] - 1;
  }
  return result;
}

}  // namespace graspscope::sessions
