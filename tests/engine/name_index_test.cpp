// NameIndex (engine/name_index.hpp): names to positions, for a diagram's blocks and the registry's
// block types. Every name it holds is found at its position, and no other name is found: names of
// every length from 0 to 40 (its hash reads 8 bytes at a time, then a tail of 1 to 7 in two
// overlapping reads, or 1 to 3 bytes alone), names that differ in one byte at each place, and
// names that are the same bytes at different lengths.
#include "engine/name_index.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace blockrun {
namespace {

TEST(NameIndex, FindsEveryNameItHoldsAndNoOther) {
  std::vector<std::string> names;
  NameIndex index;  // grown as names come, from empty
  for (int i = 0; i < 5000; ++i) {
    names.push_back("b" + std::to_string(i * 7919 % 100003));
    index.insert(names.back(), names.size() - 1);
  }
  EXPECT_EQ(index.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto at = index.find(names[i]);
    ASSERT_TRUE(at.has_value()) << names[i];
    EXPECT_EQ(*at, i);
  }
  EXPECT_FALSE(index.find("b").has_value());
  EXPECT_FALSE(index.find("nope").has_value());
  EXPECT_FALSE(NameIndex().find("b0").has_value());
}

TEST(NameIndex, ReservedOnceItHoldsTheSame) {
  std::vector<std::string> names = {"a", "b", "gain_1", "", "a_very_long_block_name_beyond_the_small_string"};
  NameIndex index;
  index.reserve(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) index.insert(names[i], i);
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(index.find(names[i]), i);
}

TEST(NameIndex, TellsApartNamesOfEveryLengthAndEveryByte) {
  std::vector<std::string> names;
  for (std::size_t length = 0; length <= 40; ++length) {
    const std::string base(length, 'x');
    names.push_back(base);  // the same bytes at each length: told apart by the length alone
    for (std::size_t at = 0; at < length; ++at) {
      std::string one_off = base;
      one_off[at] = 'y';  // one byte changed, at each place of the head and of the tail
      names.push_back(one_off);
    }
  }
  NameIndex index;
  for (std::size_t i = 0; i < names.size(); ++i) index.insert(names[i], i);
  ASSERT_EQ(index.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(index.find(names[i]), i) << '"' << names[i] << '"';
  EXPECT_FALSE(index.find(std::string(41, 'x')).has_value());
  EXPECT_FALSE(index.find("xz").has_value());
}

TEST(NameIndex, InsertNewGivesTheFirstPositionOfANameItHoldsAndKeepsIt) {
  NameIndex index;
  EXPECT_FALSE(index.insert_new("sum", 0).has_value());
  EXPECT_FALSE(index.insert_new("gain", 1).has_value());
  EXPECT_EQ(index.insert_new("sum", 7), 0u);  // there already: its position, and not added again
  EXPECT_EQ(index.size(), 2u);
  EXPECT_EQ(index.find("sum"), 0u);
  EXPECT_EQ(index.find("gain"), 1u);
}

}  // namespace
}  // namespace blockrun
