#include "imaging/mosaic/compose/block_order.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

namespace fleetmap::imaging {
namespace {

TEST(ComposeOrder, CoversEveryPixelOnceInBatchesOfNeighbours) {
  // 2 300 x 1 100 px in blocks of 512: 5 x 3 blocks, the last column and
  // row partial; tiles of 2 x 2 blocks, batches of at least 4.
  const auto batches = ComposeOrder(2300, 1100, 512, 2, 4);
  long long area = 0;
  std::set<std::pair<int, int>> seen;
  std::vector<BlockRect> order;
  for (const auto& batch : batches) {
    EXPECT_LE(batch.size(), 4u);
    for (const BlockRect& b : batch) {
      EXPECT_TRUE(seen.insert({b.x, b.y}).second) << b.x << "," << b.y;
      EXPECT_EQ(b.x % 512, 0);
      EXPECT_EQ(b.y % 512, 0);
      EXPECT_EQ(b.width, std::min(512, 2300 - b.x));
      EXPECT_EQ(b.height, std::min(512, 1100 - b.y));
      area += static_cast<long long>(b.width) * b.height;
      order.push_back(b);
    }
  }
  EXPECT_EQ(area, 2300LL * 1100);
  EXPECT_EQ(seen.size(), 15u);
  // Consecutive blocks are neighbours within a tile, or across the seam
  // between two tiles, or the band's turn: never a jump across the map.
  for (size_t k = 1; k < order.size(); ++k) {
    EXPECT_LE(std::abs(order[k].x - order[k - 1].x), 2 * 512) << k;
    EXPECT_LE(std::abs(order[k].y - order[k - 1].y), 2 * 512) << k;
  }
  // The second band runs right to left: it starts in the last column.
  EXPECT_EQ(order[10].x, 2048);
  EXPECT_EQ(order[10].y, 1024);
}

TEST(ComposeOrder, OneBlockTilesAreABoustrophedonOfRows) {
  const auto batches = ComposeOrder(1024, 1024, 512, 1, 8);
  ASSERT_EQ(batches.size(), 1u);
  const std::vector<BlockRect>& b = batches[0];
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(std::make_pair(b[0].x, b[0].y), std::make_pair(0, 0));
  EXPECT_EQ(std::make_pair(b[1].x, b[1].y), std::make_pair(512, 0));
  EXPECT_EQ(std::make_pair(b[2].x, b[2].y), std::make_pair(512, 512));
  EXPECT_EQ(std::make_pair(b[3].x, b[3].y), std::make_pair(0, 512));
}

}  // namespace
}  // namespace fleetmap::imaging
