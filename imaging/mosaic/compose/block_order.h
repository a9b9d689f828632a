#pragma once
#include <vector>

namespace fleetmap::imaging {

/// One output block: its pixel origin and size.
struct BlockRect {
  int x = 0, y = 0, width = 0, height = 0;
};

/// The blocks of a `width` x `height` map in the order they are composed,
/// cut into batches of at least `batch_blocks` (each batch is composed in
/// parallel, then written in order). The order keeps neighbours close, so
/// that the photos one block needs are still decoded for the next: bands
/// of `tile_blocks` block rows, swept left to right then right to left, in
/// tiles of `tile_blocks` x `tile_blocks` blocks, row by row inside a tile
/// (each row in the band's direction).
std::vector<std::vector<BlockRect>> ComposeOrder(int width, int height, int block_px,
                                                 int tile_blocks, int batch_blocks);

}  // namespace fleetmap::imaging
