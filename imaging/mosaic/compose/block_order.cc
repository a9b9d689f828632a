#include "imaging/mosaic/compose/block_order.h"

#include <algorithm>

namespace fleetmap::imaging {

std::vector<std::vector<BlockRect>> ComposeOrder(int width, int height, int block_px,
                                                 int tile_blocks, int batch_blocks) {
  const int cols = (width + block_px - 1) / block_px, rows = (height + block_px - 1) / block_px;
  const int t = std::max(1, tile_blocks);
  std::vector<BlockRect> order;
  order.reserve(static_cast<size_t>(cols) * rows);
  for (int band = 0; band * t < rows; ++band) {
    const int tiles = (cols + t - 1) / t;
    for (int k = 0; k < tiles; ++k) {
      const int tile = band % 2 == 0 ? k : tiles - 1 - k;
      const int first = tile * t, last = std::min(cols, (tile + 1) * t) - 1;
      for (int j = band * t; j < std::min(rows, (band + 1) * t); ++j) {
        for (int m = 0; m <= last - first; ++m) {
          const int i = band % 2 == 0 ? first + m : last - m;
          const int x = i * block_px, y = j * block_px;
          order.push_back({x, y, std::min(block_px, width - x), std::min(block_px, height - y)});
        }
      }
    }
  }
  std::vector<std::vector<BlockRect>> batches;
  const size_t per = static_cast<size_t>(std::max(1, batch_blocks));
  for (size_t k = 0; k < order.size(); k += per) {
    batches.emplace_back(order.begin() + k, order.begin() + std::min(order.size(), k + per));
  }
  return batches;
}

}  // namespace fleetmap::imaging
