// A metric's values in the order they were read, stored as float32 while every value is one
// exactly (a Dex-Net dataset stores its metrics as float32: at its millions of datapoints, half
// the memory of float64) and as float64 from the first value that is not, every earlier value
// widened exactly. Reads give doubles either way: what is stored is exactly what was read.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

class GRASPSCOPE_SESSIONS_API MetricValues {
 public:
  MetricValues() = default;
  explicit MetricValues(std::span<const double> values) { append(values); }

  std::size_t size() const { return float32_ ? floats_.size() : doubles_.size(); }
  bool empty() const { return size() == 0; }
  double operator[](std::size_t i) const { return float32_ ? floats_[i] : doubles_[i]; }
  // Whether the values are stored as float32; floats() holds them then, doubles() otherwise.
  bool is_float32() const { return float32_; }
  std::span<const float> floats() const { return floats_; }
  std::span<const double> doubles() const { return doubles_; }

  void reserve(std::size_t n);
  void append(std::span<const double> values);
  void append(const MetricValues& more);
  // Moves count values from `from` down to `to` (<= from), as a compaction does.
  void move_down(std::size_t from, std::size_t count, std::size_t to);
  // Keeps the first n values (n <= size()) and frees the rest of the storage.
  void truncate(std::size_t n);

  // The same values (NaN equal to nothing), whatever their storage.
  bool operator==(const MetricValues& other) const;

 private:
  void widen();

  bool float32_ = true;
  std::vector<float> floats_;
  std::vector<double> doubles_;
};

}  // namespace graspscope::sessions
