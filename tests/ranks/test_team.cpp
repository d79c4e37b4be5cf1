// The shares of ranks/team.h: contiguous, in rank order, covering every item once, differing
// by at most one item; a team of one rank owns everything and its collectives are the identity.
#include <gtest/gtest.h>

#include "ranks/team.h"

namespace {

using qflow::ranks::share_of;
using qflow::ranks::Team;

TEST(Team, AloneOwnsEverythingAndItsCollectivesAreTheIdentity) {
  const Team team = Team::alone();
  EXPECT_EQ(team.size(), 1);
  EXPECT_TRUE(team.leader());
  EXPECT_EQ(team.share(10), (std::pair<std::size_t, std::size_t>{0, 10}));
  EXPECT_EQ(team.sum(7), 7u);
  EXPECT_EQ(team.all_gather({1.0, 2.0}, 1, 2), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(team.gather({3.0, 4.0, 5.0}), (std::vector<double>{3.0, 4.0, 5.0}));
  EXPECT_EQ(team.broadcast("runs/a"), "runs/a");
}

TEST(Team, TheSharesOfAnyRankCountTileTheItemsInOrder) {
  for (int ranks : {1, 2, 3, 7, 64}) {
    for (std::size_t items : {0u, 1u, 2u, 7u, 1000u, 1001u}) {
      std::size_t next = 0, smallest = items, largest = 0;
      for (int r = 0; r < ranks; ++r) {
        const auto [first, last] = share_of(items, r, ranks);
        EXPECT_EQ(first, next) << items << " items over " << ranks << " ranks, rank " << r;
        ASSERT_GE(last, first);
        smallest = std::min(smallest, last - first), largest = std::max(largest, last - first);
        next = last;
      }
      EXPECT_EQ(next, items) << items << " items over " << ranks << " ranks";
      EXPECT_LE(largest - smallest, 1u) << items << " items over " << ranks << " ranks";
    }
  }
}

}  // namespace
