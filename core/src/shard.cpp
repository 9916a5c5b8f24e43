#include "graspscope/core/shard.hpp"

#include <charconv>

#include "graspscope/core/error.hpp"

namespace graspscope {
namespace {

// floor(part * items / count) without overflow for any items and count <= kMaxShards.
std::size_t boundary(std::size_t part, std::size_t items, std::size_t count) {
  return (items / count) * part + (items % count) * part / count;
}

}  // namespace

std::size_t Shard::first(std::size_t items) const { return boundary(index, items, count); }

std::size_t Shard::last(std::size_t items) const { return boundary(index + 1, items, count); }

bool Shard::holds(std::size_t item, std::size_t items) const {
  return item >= first(items) && item < last(items);
}

std::string Shard::text() const { return std::to_string(index) + "/" + std::to_string(count); }

Shard parse_shard(const std::string& text, const std::string& what) {
  const auto fail = [&] {
    throw Error(what + ": '" + text +
                "' is not I/N with 0 <= I < N <= " + std::to_string(kMaxShards));
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) fail();
  Shard shard;
  const char* begin = text.data();
  const char* end = begin + text.size();
  const auto index = std::from_chars(begin, begin + slash, shard.index);
  const auto count = std::from_chars(begin + slash + 1, end, shard.count);
  if (index.ec != std::errc() || index.ptr != begin + slash || slash == 0 ||
      count.ec != std::errc() || count.ptr != end || slash + 1 == text.size())
    fail();
  if (shard.count == 0 || shard.count > kMaxShards || shard.index >= shard.count) fail();
  return shard;
}

}  // namespace graspscope
