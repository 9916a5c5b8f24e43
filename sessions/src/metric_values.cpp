#include "graspscope/sessions/metric_values.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {

namespace {

// Whether v reads back the same from float32 (NaN as NaN: its payload means nothing here).
bool fits_float32(double v) {
  if (!std::isfinite(v)) return true;
  return std::fabs(v) <= std::numeric_limits<float>::max() &&
         static_cast<double>(static_cast<float>(v)) == v;
}

}  // namespace

void MetricValues::reserve(std::size_t n) {
  if (float32_)
    floats_.reserve(n);
  else
    doubles_.reserve(n);
}

void MetricValues::widen() {
  doubles_.reserve(floats_.capacity());  // room for what was reserved
  doubles_.assign(floats_.begin(), floats_.end());
  std::vector<float>().swap(floats_);
  float32_ = false;
}

void MetricValues::append(std::span<const double> values) {
  if (float32_ && !std::all_of(values.begin(), values.end(), fits_float32)) widen();
  if (float32_)
    for (const double v : values) floats_.push_back(static_cast<float>(v));
  else
    doubles_.insert(doubles_.end(), values.begin(), values.end());
}

void MetricValues::append(const MetricValues& more) {
  if (float32_ && !more.float32_) widen();
  if (float32_)
    floats_.insert(floats_.end(), more.floats_.begin(), more.floats_.end());
  else
    for (std::size_t i = 0; i < more.size(); ++i) doubles_.push_back(more[i]);
}

void MetricValues::move_down(std::size_t from, std::size_t count, std::size_t to) {
  GS_CHECK(to <= from && from + count <= size(), "values moved down within the column");
  if (float32_)
    std::copy_n(floats_.begin() + from, count, floats_.begin() + to);
  else
    std::copy_n(doubles_.begin() + from, count, doubles_.begin() + to);
}

void MetricValues::truncate(std::size_t n) {
  GS_CHECK(n <= size(), "a column truncated to at most its size");
  floats_.resize(float32_ ? n : 0);
  doubles_.resize(float32_ ? 0 : n);
  floats_.shrink_to_fit();
  doubles_.shrink_to_fit();
}

bool MetricValues::operator==(const MetricValues& other) const {
  if (size() != other.size()) return false;
  for (std::size_t i = 0; i < size(); ++i)
    if ((*this)[i] != other[i]) return false;
  return true;
}

}  // namespace graspscope::sessions
