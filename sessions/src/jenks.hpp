// Exact Jenks natural breaks: the optimal 1-D k-means partition of values into k contiguous
// classes with the least within-class sum of squares. Ckmeans.1d.dp's dynamic programme over the
// sorted distinct values, D[q][i] = min_j D[q-1][j-1] + ssq(j, i), each row's minima found in
// linear time by SMAWK (the best j never moves left as i grows: the costs are totally monotone),
// so O(k m) time, m the number of distinct values: ties are collapsed into counts first, so the
// many equal labels of a dataset cost nothing. The programme runs on E[q][i] = D[q][i] - (the
// sum of x^2 over values 0 .. i), whose class cost is -(sum of x)^2 / count: the same minima
// without prefix sums of x^2. Memory: the prefix sums of count and x (12 bytes a distinct
// value), one row of the programme updated in place (8 bytes) and, per row, the best starts as
// a monotone bit sequence (2 bits) for backtracking. Exact: no restarts, no sampling.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

// Sorted distinct values with their multiplicities.
struct WeightedValues {
  std::vector<double> values;
  std::vector<std::uint32_t> weights;
};
// Sorts finite values ascending: an LSD radix sort on the values' bits (passes of 11 bits, the
// passes whose digit is the same for every value skipped), linear in n and several times faster
// than std::sort on the millions of values of a dataset. Needs one scratch buffer of n words (of
// n 32-bit keys, in three passes, when a float32 holds every value exactly).
GRASPSCOPE_SESSIONS_INTERNAL void sort_values(std::vector<double>& values);

// values must be sorted ascending and finite.
GRASPSCOPE_SESSIONS_INTERNAL WeightedValues collapse_sorted(std::span<const double> sorted);

// The programme's input: prefix sums of count and count x over the distinct values in
// ascending order, and the sum of count x^2 over them all, x shifted by a value near the middle
// for precision (Ckmeans.1d.dp's choice). Built one distinct value at a time, so a caller can
// stream them from sorted data.
class GRASPSCOPE_SESSIONS_INTERNAL JenksCosts {
 public:
  JenksCosts(std::size_t distinct, double shift);
  void add(double value, std::uint32_t count);  // the next distinct value, ascending
  std::size_t size() const { return size_; }
  // How many values (with multiplicity) lie before distinct value s.
  std::uint32_t count_before(std::size_t s) const { return prefix_[s].count; }
  // The class of distinct values j .. i inclusive: its sum of squares less the sum of x^2 over
  // it, -(sum of x)^2 / count. Over any partition of the values the two differ by
  // sum_of_squares() alone.
  double operator()(std::size_t j, std::size_t i) const {
    const Prefix& a = prefix_[j];
    const Prefix& b = prefix_[i + 1];
    const double s1 = b.s1 - a.s1;
    return -(s1 * s1) / static_cast<double>(b.count - a.count);
  }
  double sum_of_squares() const { return s2_; }  // of count x^2 over every value

 private:
#pragma pack(push, 4)
  struct Prefix {
    double s1 = 0.0;
    std::uint32_t count = 0;  // fewer than 2^32 values (GS_CHECK)
  };
#pragma pack(pop)
  static_assert(sizeof(Prefix) == 12);
  double shift_;
  double s2_ = 0.0;
  std::size_t size_ = 0;
  std::vector<Prefix> prefix_;
};

struct JenksPartition {
  // Index into the distinct values where each class starts; min(k, distinct values) classes,
  // starts[0] = 0, strictly ascending.
  std::vector<std::size_t> starts;
  double within_ss = 0.0;  // the optimal weighted within-class sum of squares
};

// k >= 1 (GS_CHECK); no values gives no classes. costs must hold all its distinct values.
// leaf_rows: the most rows SMAWK solves at once below the bisection (its buffers take 12 bytes
// a row, 3 MB for each of the two solvers that run at once; the bisection's levels above cost
// one evaluation a value each, against SMAWK's 16); a test sets it small to run the bisection on
// small inputs.
constexpr std::size_t kJenksLeafRows = std::size_t{1} << 18;
GRASPSCOPE_SESSIONS_INTERNAL JenksPartition exact_jenks(const JenksCosts& costs, int k,
                                                        std::size_t leaf_rows = kJenksLeafRows);
GRASPSCOPE_SESSIONS_INTERNAL JenksPartition exact_jenks(const WeightedValues& values, int k,
                                                        std::size_t leaf_rows = kJenksLeafRows);

}  // namespace graspscope::sessions
