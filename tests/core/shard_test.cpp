#include "graspscope/core/shard.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "graspscope/core/error.hpp"

namespace graspscope {
namespace {

// The shard contract over random job sizes and part counts: every item in exactly one part,
// parts contiguous and in order, sizes within one of each other, the same index the same items.
TEST(Shard, EveryItemInExactlyOneBalancedPart) {
  std::mt19937_64 random(7);
  for (int trial = 0; trial < 500; ++trial) {
    const std::size_t items = random() % 2000;
    const std::size_t count = 1 + random() % 64;
    std::vector<int> owners(items, 0);
    std::size_t smallest = items, largest = 0, expected_first = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const Shard shard{i, count};
      EXPECT_EQ(shard.first(items), expected_first);
      expected_first = shard.last(items);
      for (std::size_t item = shard.first(items); item < shard.last(items); ++item) ++owners[item];
      smallest = std::min(smallest, shard.last(items) - shard.first(items));
      largest = std::max(largest, shard.last(items) - shard.first(items));
      EXPECT_EQ(Shard({i, count}).first(items), shard.first(items));
    }
    EXPECT_EQ(expected_first, items);
    for (std::size_t item = 0; item < items; ++item) ASSERT_EQ(owners[item], 1) << item;
    EXPECT_LE(largest - smallest, 1u) << items << " items in " << count;
  }
}

TEST(Shard, HoldsMatchesTheRange) {
  const Shard shard{2, 5};  // 12 items: 2, 2, 2, 3, 3 -> part 2 holds [4, 7)
  EXPECT_EQ(shard.first(12), 4u);
  EXPECT_EQ(shard.last(12), 7u);
  EXPECT_FALSE(shard.holds(3, 12));
  EXPECT_TRUE(shard.holds(4, 12));
  EXPECT_TRUE(shard.holds(6, 12));
  EXPECT_FALSE(shard.holds(7, 12));
}

TEST(Shard, ParsesIndexOverCount) {
  const Shard shard = parse_shard("3/8", "--shard");
  EXPECT_EQ(shard.index, 3u);
  EXPECT_EQ(shard.count, 8u);
  EXPECT_EQ(shard.text(), "3/8");
  for (const char* bad : {"", "3", "/8", "3/", "8/8", "1/0", "-1/4", "1/4x", "a/b", " 1/4",
                          "99999999999999999999/4", "0/1000001"}) {
    EXPECT_THROW(parse_shard(bad, "--shard"), Error) << bad;
  }
  try {
    parse_shard("4/4", "--shard");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--shard: '4/4'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspscope
