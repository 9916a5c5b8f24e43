// A filter over a dataset's scalar fields, as FiftyOne's views filter samples:
//   robust_ferrari_canny > 0.002 and collision_free == 0
//   not (ferrari_canny <= 1e-4) or (obj_labels == 3)
// Comparisons (<, <=, >, >=, ==, !=) of a field with a number, either way round, joined by and,
// or, not and parentheses; and binds tighter than or. A NaN value fails every comparison but !=.
// Values are compared at the fields' precision, float32, as numpy compares a float32 array with a
// Python number: `metric > 0.002` is false for a stored 0.002.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

class GRASPSCOPE_SESSIONS_API DatapointFilter {
 public:
  // Error quoting the expression and naming what was found where a field, a number, an
  // operator or a parenthesis was expected.
  explicit DatapointFilter(const std::string& expression);
  ~DatapointFilter();
  DatapointFilter(DatapointFilter&&) noexcept;
  DatapointFilter& operator=(DatapointFilter&&) noexcept;

  // The fields it reads, sorted, each once.
  const std::vector<std::string>& fields() const { return fields_; }
  // columns: each of fields() with the same number of values; 1 where the datapoint matches.
  std::vector<std::uint8_t> evaluate(
      const std::map<std::string, std::span<const float>>& columns) const;

  struct Node;

 private:
  std::unique_ptr<Node> root_;
  std::vector<std::string> fields_;
};

}  // namespace graspscope::sessions
