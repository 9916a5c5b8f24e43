#include "jenks.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "graspscope/core/error.hpp"
#include "graspscope/core/parallel.hpp"

namespace graspscope::sessions {

namespace {

constexpr int kRadixBits = 11, kBuckets = 1 << kRadixBits;
using Histograms = std::vector<std::array<std::size_t, kBuckets>>;  // one a digit

// Order-preserving unsigned keys of floating-point values: negative values have all bits
// flipped, others the sign bit set.
template <typename Key, typename Float>
Key key_of(Float value) {
  constexpr Key kSign = Key{1} << (8 * sizeof(Key) - 1);
  const Key bits = std::bit_cast<Key>(value);
  return (bits & kSign) ? ~bits : bits | kSign;
}

template <typename Key, typename Float>
Float value_of(Key key) {
  constexpr Key kSign = Key{1} << (8 * sizeof(Key) - 1);
  return std::bit_cast<Float>((key & kSign) ? key & ~kSign : ~key);
}

// The n keys at `in` sorted by LSD passes of kRadixBits, through a second buffer of as many at
// `out`, read and written by memcpy (either may be another type's storage); count holds each
// digit's histogram. A digit that every key shares leaves the order as it is and is skipped
// (values from float32 have 29 zero low bits, values of one binade share the exponent). Returns
// the buffer that holds the sorted keys.
template <typename Key>
unsigned char* radix_passes(unsigned char* in, unsigned char* out, std::size_t n,
                            Histograms& count) {
  for (std::size_t d = 0; d < count.size(); ++d) {
    std::array<std::size_t, kBuckets>& c = count[d];
    const int shift = static_cast<int>(d) * kRadixBits;
    if (std::find(c.begin(), c.end(), n) != c.end()) continue;
    std::size_t offset = 0;
    for (std::size_t& b : c) {
      const std::size_t here = b;
      b = offset;
      offset += here;
    }
    for (std::size_t i = 0; i < n; ++i) {
      Key key;
      std::memcpy(&key, in + sizeof(Key) * i, sizeof(Key));
      std::memcpy(out + sizeof(Key) * c[(key >> shift) & (kBuckets - 1)]++, &key, sizeof(Key));
    }
    std::swap(in, out);
  }
  return in;
}

template <typename Key>
Histograms histograms_of(const Key* keys, std::size_t n) {
  Histograms count((8 * sizeof(Key) + kRadixBits - 1) / kRadixBits);
  for (auto& c : count) c.fill(0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t d = 0; d < count.size(); ++d)
      ++count[d][(keys[i] >> (d * kRadixBits)) & (kBuckets - 1)];
  return count;
}

}  // namespace

void sort_values(std::vector<double>& values) {
  constexpr std::size_t kSmall = 4096;  // below this std::sort wins
  const std::size_t n = values.size();
  if (n < kSmall) {
    std::sort(values.begin(), values.end());
    return;
  }
  auto* storage = reinterpret_cast<unsigned char*>(values.data());
  const bool from_float32 = std::all_of(values.begin(), values.end(), [](double v) {
    return std::fabs(v) <= std::numeric_limits<float>::max() &&
           static_cast<double>(static_cast<float>(v)) == v;
  });
  if (from_float32) {
    // Values a float32 holds exactly (a dataset's metric, as a rule) sort as 32-bit keys: three
    // passes over half the bytes. The second buffer is the front half of the values' storage.
    std::vector<std::uint32_t> keys(n);
    for (std::size_t i = 0; i < n; ++i)
      keys[i] = key_of<std::uint32_t>(static_cast<float>(values[i]));
    Histograms count = histograms_of(keys.data(), n);
    const unsigned char* sorted = radix_passes<std::uint32_t>(
        reinterpret_cast<unsigned char*>(keys.data()), storage, n, count);
    // From the last: the double written at 8 i covers keys 2 i and 2 i + 1, already read.
    for (std::size_t i = n; i-- > 0;) {
      std::uint32_t key;
      std::memcpy(&key, sorted + 4 * i, 4);
      values[i] = static_cast<double>(value_of<std::uint32_t, float>(key));
    }
    return;
  }
  // The keys live in the values' own storage and one scratch buffer.
  std::vector<std::uint64_t> scratch(n);
  for (std::size_t i = 0; i < n; ++i) scratch[i] = key_of<std::uint64_t>(values[i]);
  Histograms count = histograms_of(scratch.data(), n);
  const unsigned char* sorted = radix_passes<std::uint64_t>(
      reinterpret_cast<unsigned char*>(scratch.data()), storage, n, count);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t key;
    std::memcpy(&key, sorted + 8 * i, 8);
    values[i] = value_of<std::uint64_t, double>(key);
  }
}

WeightedValues collapse_sorted(std::span<const double> sorted) {
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i) distinct += i == 0 || sorted[i] != sorted[i - 1];
  WeightedValues out;
  out.values.reserve(distinct);
  out.weights.reserve(distinct);
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (i > 0 && sorted[i] == sorted[i - 1]) {
      ++out.weights.back();
    } else {
      out.values.push_back(sorted[i]);
      out.weights.push_back(1);
    }
  }
  return out;
}

JenksCosts::JenksCosts(std::size_t distinct, double shift) : shift_(shift), prefix_(distinct + 1) {}

void JenksCosts::add(double value, std::uint32_t count) {
  GS_CHECK(size_ + 1 < prefix_.size(), "more distinct values than JenksCosts was sized for");
  const Prefix p = prefix_[size_];
  GS_CHECK(count <= std::numeric_limits<std::uint32_t>::max() - p.count,
           "Jenks takes fewer than 2^32 values");
  const double x = value - shift_, w = count;
  prefix_[size_ + 1] = {p.s1 + w * x, p.count + count};
  s2_ += w * x * x;
  ++size_;
}

namespace {

// One row's best starts a[lo] <= ... <= a[hi] (>= base), kept for backtracking as a bit sequence:
// for each row in turn, a[i] - a[i - 1] zeros and a one (a[lo - 1] = base). At most 2 bits a row.
// Row i's one lies at position (i - lo) + (a[i] - base), so rows may be put in any order; rows
// whose positions share no word may be put from two threads at once.
class MonotoneStarts {
 public:
  MonotoneStarts() = default;
  MonotoneStarts(std::size_t lo, std::size_t hi, std::size_t base)
      : lo_(lo), base_(base), words_((2 * (hi - lo + 1) + 63) / 64 + 1, 0) {}

  // Where row's one lies.
  std::size_t position(std::size_t row, std::size_t start) const {
    GS_CHECK(row >= lo_ && start >= base_ && (row - lo_) + (start - base_) < 64 * words_.size(),
             "a start outside its window");
    return (row - lo_) + (start - base_);
  }

  void put(std::size_t position) { words_[position / 64] |= std::uint64_t{1} << (position % 64); }

  std::size_t get(std::size_t row) const {
    std::size_t ones = row - lo_ + 1;  // the position of this many-th one
    for (std::size_t w = 0;; ++w) {
      std::uint64_t word = words_[w];
      const std::size_t here = static_cast<std::size_t>(std::popcount(word));
      if (here < ones) {
        ones -= here;
        continue;
      }
      for (std::size_t k = 1; k < ones; ++k) word &= word - 1;  // drop the lower ones
      const std::size_t position = 64 * w + static_cast<std::size_t>(std::countr_zero(word));
      return base_ + position - (row - lo_);
    }
  }

 private:
  std::size_t lo_ = 0, base_ = 0;
  std::vector<std::uint64_t> words_;
};

// The starts from .. to - 1 as SMAWK's first columns. (std::views::iota does not compile with
// clang 14 over libstdc++ 12, the fuzz build's pair.)
struct Starts {
  std::size_t from = 0, to = 0;
  struct Iterator {
    std::size_t at;
    std::size_t operator*() const { return at; }
    Iterator& operator++() {
      ++at;
      return *this;
    }
    bool operator!=(const Iterator& other) const { return at != other.at; }
  };
  Iterator begin() const { return {from}; }
  Iterator end() const { return {to}; }
  std::size_t size() const { return to - from; }
};

// Row i's leftmost best start among jlo .. jhi (<= i): the least row[j - 1] + cost(j, i).
struct Best {
  double value = std::numeric_limits<double>::infinity();
  std::size_t j = 0;
};

Best best_start(const JenksCosts& cost, const double* row, std::size_t i, std::size_t jlo,
                std::size_t jhi) {
  Best best{std::numeric_limits<double>::infinity(), jlo};
  for (std::size_t j = jlo; j <= jhi; ++j) {
    const double c = row[j - 1] + cost(j, i);
    if (c < best.value) best = {c, j};
  }
  return best;
}

constexpr std::size_t kChunk = std::size_t{1} << 16;  // values a task of the pool takes

// The same in chunks on the pool, their bests taken in order (ties to the lower j).
Best best_start_on_all_cores(const JenksCosts& cost, const double* row, std::size_t i,
                             std::size_t jlo, std::size_t jhi) {
  std::vector<Best> bests((jhi - jlo) / kChunk + 1);
  parallel_for(bests.size(), [&](std::size_t c) {
    bests[c] =
        best_start(cost, row, i, jlo + c * kChunk, std::min(jhi, jlo + (c + 1) * kChunk - 1));
  });
  Best best = bests.front();
  for (const Best& b : bests)
    if (b.value < best.value) best = b;
  return best;
}

// One row of the programme, E[q][i] = min_j E[q-1][j-1] + cost(j, i), for rows lo .. hi over
// starts j in [jlo, jhi], in place: `row` holds E[q-1] on entry and E[q] on return. Bisection at
// the top (the best start of the middle row splits the rest into two independent halves, solved
// right half first so that every entry a half still reads is still E[q-1]) and SMAWK on the
// parts of at most leaf_rows rows, whose work buffers stay small (12 bytes a row).
//
// On two or more threads the first bisection's halves run at once, each with its own solver:
// the right half in place as before, the left half in place below the first entry the right
// half reads (its middle row's best start - 1) and into a side buffer from there, copied into
// the row once both are done. The starts the two put into one word of the bit sequence wait
// until then too. Every entry is computed as on one thread: the same row bit for bit.
class RowSolver {
 public:
  RowSolver(const JenksCosts& cost, double* row, MonotoneStarts& starts, std::size_t leaf_rows)
      : cost_(cost), row_(row), starts_(starts), leaf_rows_(leaf_rows) {}

  void solve(std::size_t lo, std::size_t hi, std::size_t jlo, std::size_t jhi) {
    if (lo > hi) return;
    if (hi - lo < leaf_rows_) return leaf(lo, hi, jlo, std::min(jhi, hi));
    const std::size_t mid = lo + (hi - lo) / 2;
    const Best best = best_start(cost_, row_, mid, jlo, std::min(mid, jhi));
    solve(mid + 1, hi, best.j, jhi);
    put(mid, best.j, best.value);
    if (mid > lo) solve(lo, mid - 1, jlo, best.j);
  }

  // solve(), the first bisection's halves at once where there are two threads.
  void solve_on_all_cores(std::size_t lo, std::size_t hi, std::size_t jlo, std::size_t jhi) {
    if (lo > hi || hi - lo < leaf_rows_ || thread_count() < 2) return solve(lo, hi, jlo, jhi);
    const std::size_t mid = lo + (hi - lo) / 2;
    const Best best = best_start_on_all_cores(cost_, row_, mid, jlo, std::min(mid, jhi));
    const std::size_t shared = starts_.position(mid, best.j) / 64;
    RowSolver left(cost_, row_, starts_, leaf_rows_), right(cost_, row_, starts_, leaf_rows_);
    left.shared_word_ = right.shared_word_ = shared;
    left.side_from_ = std::max(best.j - 1, lo);
    left.side_.resize(mid - left.side_from_);
    parallel_for(2, [&](std::size_t half) {
      if (half == 1) right.solve(mid + 1, hi, best.j, jhi);
      if (half == 0 && mid > lo) left.solve(lo, mid - 1, jlo, best.j);
    });
    std::copy(left.side_.begin(), left.side_.end(), row_ + left.side_from_);
    for (const RowSolver* half : {&left, &right})
      for (const std::size_t position : half->deferred_) starts_.put(position);
    put(mid, best.j, best.value);
  }

 private:
  using Index = std::uint32_t;  // JenksCosts holds fewer than 2^32 values

  double entry(std::size_t i, std::size_t j) const {
    return j <= i ? row_[j - 1] + cost_(j, i) : std::numeric_limits<double>::infinity();
  }

  // Row i's entry E[q][i] and its best start j.
  void put(std::size_t i, std::size_t j, double value) {
    if (i >= side_from_)
      side_[i - side_from_] = value;
    else
      row_[i] = value;
    const std::size_t position = starts_.position(i, j);
    if (position / 64 == shared_word_)
      deferred_.push_back(position);
    else
      starts_.put(position);
  }

  void leaf(std::size_t lo, std::size_t hi, std::size_t jlo, std::size_t jhi) {
    leaf_lo_ = lo;
    best_.assign(hi - lo + 1, 0);
    smawk(lo, 1, hi - lo + 1, Starts{jlo, jhi + 1}, 0);
    // Descending, so that the entry each row reads (its start - 1 < the row) is still E[q-1].
    for (std::size_t i = hi + 1; i-- > lo;) {
      const std::size_t j = best_[i - lo];
      put(i, j, row_[j - 1] + cost_(j, i));
    }
  }

  // Leftmost row minima of rows first + t step (t < count) over the ascending columns; the
  // result for row r goes to best_[r - leaf_lo_]. `depth` picks the level's column buffer.
  template <typename Columns>
  void smawk(std::size_t first, std::size_t step, std::size_t count, const Columns& columns,
             std::size_t depth) {
    if (count == 0) return;
    const std::size_t lo = first - leaf_lo_;
    // REDUCE: at most `count` columns can hold a row's leftmost minimum.
    std::vector<Index>& kept = reduced_[depth];
    kept.clear();
    if (columns.size() <= count) {
      for (std::size_t c : columns) kept.push_back(static_cast<Index>(c));
    } else {
      for (std::size_t c : columns) {
        while (!kept.empty()) {
          const std::size_t r = first + (kept.size() - 1) * step;
          if (entry(r, kept.back()) <= entry(r, c)) break;
          kept.pop_back();
        }
        if (kept.size() < count) kept.push_back(static_cast<Index>(c));
      }
    }
    smawk(first + step, 2 * step, count / 2, kept, depth + 1);
    // INTERPOLATE the even rows between their odd neighbours' minima.
    std::size_t k = 0;
    for (std::size_t t = 0; t < count; t += 2) {
      const std::size_t r = first + t * step;
      const std::size_t last = t + 1 < count ? best_[lo + (t + 1) * step] : kept.back();
      double best = std::numeric_limits<double>::infinity();
      std::size_t best_j = kept[k];
      for (;; ++k) {
        const double c = entry(r, kept[k]);
        if (c < best) best = c, best_j = kept[k];
        if (kept[k] == last) break;
      }
      best_[lo + t * step] = static_cast<Index>(best_j);
    }
  }

  const JenksCosts& cost_;
  double* row_;
  MonotoneStarts& starts_;
  const std::size_t leaf_rows_;
  // Where this solver runs beside another: its entries from side_from_ on go to side_, its
  // starts in the word both write to deferred_.
  std::size_t side_from_ = std::numeric_limits<std::size_t>::max();
  std::vector<double> side_;
  std::size_t shared_word_ = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> deferred_;  // bit positions
  std::size_t leaf_lo_ = 0;
  std::vector<Index> best_;
  // One column buffer per level of the recursion (at most 64 levels: count halves each time).
  std::vector<std::vector<Index>> reduced_ = std::vector<std::vector<Index>>(64);
};

}  // namespace

JenksPartition exact_jenks(const JenksCosts& cost, int k, std::size_t leaf_rows) {
  GS_CHECK(leaf_rows >= 1, "SMAWK's parts need at least one row");
  GS_CHECK(k >= 1, "Jenks needs at least one class");
  JenksPartition result;
  const std::size_t m = cost.size();
  if (m == 0) return result;
  const std::size_t classes = std::min<std::size_t>(static_cast<std::size_t>(k), m);
  result.starts.assign(classes, 0);
  if (classes == 1) {
    result.within_ss = std::max(0.0, cost(0, m - 1) + cost.sum_of_squares());
    return result;
  }
  // Row 0: one class over 0 .. i.
  std::vector<double> row(m);
  parallel_for((m + kChunk - 1) / kChunk, [&](std::size_t c) {
    for (std::size_t i = c * kChunk; i < std::min(m, (c + 1) * kChunk); ++i) row[i] = cost(0, i);
  });
  // Rows 1 .. classes - 2 in full; q + 1 classes need at least q + 1 values, and the classes
  // still to come need one value each.
  std::vector<MonotoneStarts> starts(classes - 1);
  for (std::size_t q = 1; q + 1 < classes; ++q) {
    const std::size_t hi = m - 1 - (classes - 1 - q);
    starts[q] = MonotoneStarts(q, hi, q);
    RowSolver(cost, row.data(), starts[q], leaf_rows).solve_on_all_cores(q, hi, q, hi);
  }
  // The last row only at i = m - 1.
  const std::size_t q = classes - 1;
  const Best last = best_start_on_all_cores(cost, row.data(), m - 1, q, m - 1);
  result.within_ss = std::max(0.0, last.value + cost.sum_of_squares());
  result.starts[q] = last.j;
  for (std::size_t c = q - 1; c >= 1; --c)
    result.starts[c] = starts[c].get(result.starts[c + 1] - 1);
  return result;
}

JenksPartition exact_jenks(const WeightedValues& v, int k, std::size_t leaf_rows) {
  const std::size_t m = v.values.size();
  JenksCosts cost(m, m == 0 ? 0.0 : v.values[m / 2]);
  for (std::size_t i = 0; i < m; ++i) cost.add(v.values[i], v.weights[i]);
  return exact_jenks(cost, k, leaf_rows);
}

}  // namespace graspscope::sessions
