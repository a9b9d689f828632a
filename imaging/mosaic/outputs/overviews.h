#pragma once
#include <opencv2/core.hpp>
#include <vector>

class GDALDataset;

namespace fleetmap::imaging {

/// The overview factors (2, 4, 8, ...) that GDAL's COG driver makes for an
/// image of `width` x `height`: halving until it fits in one block.
std::vector<int> OverviewFactors(int width, int height, int block_px);

/// A BGRA image at half size: each pixel the mean of the up to four it
/// covers, colours over the pixels with data (alpha > 0), alpha over all
/// (GDAL's AVERAGE resampling with an alpha band).
cv::Mat HalveBgra(const cv::Mat& bgra);

/// The block's overview pixels, one level per factor, each halved from the
/// one before (the block's origin is a multiple of every factor).
std::vector<cv::Mat> BlockPyramid(const cv::Mat& bgra, size_t levels);

/// Writes a block's pyramid into the overviews of `ds` (RGBA bands, made
/// with the factors of OverviewFactors) at block origin (`bx`, `by`) of
/// the full image; false when GDAL fails.
bool WriteBlockPyramid(GDALDataset* ds, const std::vector<int>& factors,
                       const std::vector<cv::Mat>& pyramid, int bx, int by);

}  // namespace fleetmap::imaging
