#include "graspscope/core/random_stream.hpp"

namespace graspscope {
namespace {

std::mt19937_64 seeded_engine(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(stream),
                         static_cast<std::uint32_t>(stream >> 32)};
  return std::mt19937_64(sequence);
}

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t stream)
    : seed_(seed), stream_(stream), engine_(seeded_engine(seed, stream)) {}

RandomStream RandomStream::substream(std::uint64_t index) const {
  // Mix the parent stream id with the index so that nested substreams do not collide.
  return RandomStream(seed_, (stream_ + 1) * 0x9E3779B97F4A7C15ull ^ index);
}

double RandomStream::uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(engine_);
}

double RandomStream::normal(double mean, double sigma) {
  if (sigma == 0.0) return mean;  // std::normal_distribution requires sigma > 0
  return std::normal_distribution<double>(mean, sigma)(engine_);
}

double RandomStream::gamma(double shape, double scale) {
  return std::gamma_distribution<double>(shape, scale)(engine_);
}

}  // namespace graspscope
