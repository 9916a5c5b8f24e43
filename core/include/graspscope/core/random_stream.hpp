// Seeded random streams: the same seed gives the same numbers; independent substreams are
// derived from a parent seed and an index, so that work split into parts stays reproducible.
#pragma once

#include <cstdint>
#include <random>

#include "graspscope/core/export.hpp"

namespace graspscope {

class GRASPSCOPE_CORE_API RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed, std::uint64_t stream = 0);

  // An independent stream for item `index` (a view, an object, ...), reproducible from the seed.
  RandomStream substream(std::uint64_t index) const;

  double uniform(double lo, double hi);
  double normal(double mean, double sigma);  // sigma >= 0; 0 gives the mean
  double gamma(double shape, double scale);
  std::uint64_t seed() const { return seed_; }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::uint64_t seed_;
  std::uint64_t stream_;
  std::mt19937_64 engine_;
};

}  // namespace graspscope
