// SmallVector (engine/small_vector.hpp): elements in place up to N, on the heap beyond, the
// same values either way through copies, moves and growth; elements that own memory (a block's
// ports, with their names) are moved, copied and destroyed as a std::vector's are (run under
// ASan in CI: a leak or a double free fails).
#include "engine/small_vector.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>

namespace blockrun {
namespace {

using Sources = SmallVector<std::pair<int, int>, 3>;

TEST(SmallVector, KeepsUpToNInPlaceAndGrowsOntoTheHeapBeyond) {
  Sources v;
  EXPECT_TRUE(v.empty());
  for (int i = 0; i < 3; ++i) v.emplace_back(i, 10 * i);
  EXPECT_TRUE(v.is_in_place());
  EXPECT_EQ(v.size(), 3u);
  v.push_back({3, 30});  // the fourth: onto the heap, twice the room
  EXPECT_FALSE(v.is_in_place());
  EXPECT_EQ(v.capacity(), 6u);
  ASSERT_EQ(v.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(v[static_cast<std::size_t>(i)], (std::pair<int, int>{i, 10 * i}));
  int sum = 0;
  for (const auto& [a, b] : v) sum += a + b;
  EXPECT_EQ(sum, 66);
}

TEST(SmallVector, AssignFillsOrCopiesAndReplacesWhatWasThere) {
  Sources v = {{7, 7}, {8, 8}};
  v.assign(2, {-1, -1});
  EXPECT_EQ(v, (Sources{{-1, -1}, {-1, -1}}));
  v.assign(5, {1, 2});
  EXPECT_EQ(v.size(), 5u);
  EXPECT_EQ(v[4], (std::pair<int, int>{1, 2}));
  v = {{4, 0}};
  EXPECT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], (std::pair<int, int>{4, 0}));
  EXPECT_FALSE(v == (Sources{{4, 1}}));
  EXPECT_FALSE(v == (Sources{{4, 0}, {4, 0}}));
}

TEST(SmallVector, CopiesAndMovesKeepTheValuesWhereverTheyAre) {
  for (const std::size_t count : {2u, 5u}) {  // in place, then on the heap
    SCOPED_TRACE(count);
    Sources original;
    for (std::size_t i = 0; i < count; ++i) original.emplace_back(static_cast<int>(i), -static_cast<int>(i));
    const Sources copy = original;
    EXPECT_EQ(copy, original);
    EXPECT_NE(copy.data(), original.data());

    const std::pair<int, int>* heap = original.data();
    Sources moved = std::move(original);
    EXPECT_EQ(moved, copy);
    EXPECT_TRUE(original.empty());  // NOLINT(bugprone-use-after-move): moved-from is empty
    EXPECT_TRUE(original.is_in_place());
    // A heap allocation changes hands; elements in place are copied into the new one's place.
    EXPECT_EQ(moved.data() == heap, count > 3);
    EXPECT_EQ(moved.is_in_place(), count <= 3);

    Sources assigned = {{9, 9}, {9, 9}, {9, 9}, {9, 9}};
    assigned = std::move(moved);
    EXPECT_EQ(assigned, copy);
    assigned = copy;
    EXPECT_EQ(assigned, copy);
    const Sources& same = assigned;
    assigned = same;  // to itself: unchanged
    EXPECT_EQ(assigned, copy);
  }
}

TEST(SmallVector, ElementsThatOwnMemoryAreMovedCopiedAndDestroyed) {
  using Names = SmallVector<std::string, 2>;
  const std::string long_name(40, 'x');  // too long for std::string's own place: on the heap
  Names names;
  names.push_back("in1");
  names.emplace_back(long_name);
  names.push_back(names[1]);  // an element of its own, while it grows onto the heap
  ASSERT_EQ(names.size(), 3u);
  EXPECT_FALSE(names.is_in_place());
  EXPECT_EQ(names[0], "in1");
  EXPECT_EQ(names[1], long_name);
  EXPECT_EQ(names[2], long_name);

  Names in_place = {"a", long_name};
  EXPECT_TRUE(in_place.is_in_place());
  Names moved = std::move(in_place);  // moved from place to place: the long name's heap moves with it
  EXPECT_EQ(moved, (Names{"a", long_name}));
  EXPECT_TRUE(in_place.empty());  // NOLINT(bugprone-use-after-move): moved-from is empty
  in_place = names;               // a copy, onto the heap
  EXPECT_EQ(in_place, names);
  moved = std::move(names);
  EXPECT_EQ(moved, in_place);
  moved.assign(1, "out");
  EXPECT_EQ(moved, (Names{"out"}));
  moved.clear();
  EXPECT_TRUE(moved.empty());
}

}  // namespace
}  // namespace blockrun
