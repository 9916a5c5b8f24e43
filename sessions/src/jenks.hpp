// Exact Jenks natural breaks: the optimal 1-D k-means partition of values into k contiguous
// classes with the least within-class sum of squares. Ckmeans.1d.dp's dynamic programme over the
// sorted values, D[q][i] = min_j D[q-1][j-1] + ssq(j, i), with its divide-and-conquer step (the
// best j never moves left as i grows) for O(k m log m) time, m the number of distinct values:
// ties are collapsed into weights first, so the many equal labels of a dataset cost nothing.
// Exact: no restarts, no sampling.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

// Sorted distinct values with their multiplicities.
struct WeightedValues {
  std::vector<double> values;
  std::vector<double> weights;
};
// Sorts finite values ascending: an LSD radix sort on the values' bits (six passes of 11 bits),
// linear in n and 3-4x faster than std::sort on the millions of values of a dataset.
GRASPSCOPE_SESSIONS_INTERNAL void sort_values(std::vector<double>& values);

// values must be sorted ascending and finite.
GRASPSCOPE_SESSIONS_INTERNAL WeightedValues collapse_sorted(std::span<const double> sorted);

struct JenksPartition {
  // Index into the distinct values where each class starts; min(k, distinct values) classes,
  // starts[0] = 0, strictly ascending.
  std::vector<std::size_t> starts;
  double within_ss = 0.0;  // the optimal weighted within-class sum of squares
};

// k >= 1 (GS_CHECK); no values gives no classes.
GRASPSCOPE_SESSIONS_INTERNAL JenksPartition exact_jenks(const WeightedValues& values, int k);

}  // namespace graspscope::sessions
