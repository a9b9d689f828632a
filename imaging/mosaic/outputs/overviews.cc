#include "imaging/mosaic/outputs/overviews.h"

#include <gdal_priv.h>

#include <algorithm>

namespace fleetmap::imaging {

std::vector<int> OverviewFactors(int width, int height, int block_px) {
  std::vector<int> factors;
  for (int f = 2; width > block_px || height > block_px; f *= 2) {
    factors.push_back(f);
    width = (width + 1) / 2;
    height = (height + 1) / 2;
  }
  return factors;
}

cv::Mat HalveBgra(const cv::Mat& bgra) {
  CV_Assert(bgra.type() == CV_8UC4);
  cv::Mat half((bgra.rows + 1) / 2, (bgra.cols + 1) / 2, CV_8UC4);
  for (int y = 0; y < half.rows; ++y) {
    cv::Vec4b* out = half.ptr<cv::Vec4b>(y);
    const int y0 = 2 * y, y1 = std::min(2 * y + 1, bgra.rows - 1);
    for (int x = 0; x < half.cols; ++x) {
      const int x0 = 2 * x, x1 = std::min(2 * x + 1, bgra.cols - 1);
      int sum[3] = {0, 0, 0}, alpha = 0, with_data = 0, count = 0;
      for (int yy : {y0, y1}) {
        if (yy == y1 && y1 == y0) continue;
        const cv::Vec4b* row = bgra.ptr<cv::Vec4b>(yy);
        for (int xx : {x0, x1}) {
          if (xx == x1 && x1 == x0) continue;
          const cv::Vec4b& p = row[xx];
          ++count;
          alpha += p[3];
          if (p[3] == 0) continue;
          ++with_data;
          for (int c = 0; c < 3; ++c) sum[c] += p[c];
        }
      }
      if (with_data == 0) {
        out[x] = cv::Vec4b(0, 0, 0, 0);
        continue;
      }
      cv::Vec4b v;
      for (int c = 0; c < 3; ++c) v[c] = static_cast<uchar>((sum[c] + with_data / 2) / with_data);
      v[3] = static_cast<uchar>(std::max(1, (alpha + count / 2) / count));
      out[x] = v;
    }
  }
  return half;
}

std::vector<cv::Mat> BlockPyramid(const cv::Mat& bgra, size_t levels) {
  std::vector<cv::Mat> pyramid;
  const cv::Mat* from = &bgra;
  for (size_t k = 0; k < levels; ++k) {
    pyramid.push_back(HalveBgra(*from));
    from = &pyramid.back();
  }
  return pyramid;
}

bool WriteBlockPyramid(GDALDataset* ds, const std::vector<int>& factors,
                       const std::vector<cv::Mat>& pyramid, int bx, int by) {
  for (size_t k = 0; k < pyramid.size() && k < factors.size(); ++k) {
    const cv::Mat& level = pyramid[k];
    const int x = bx / factors[k], y = by / factors[k];
    for (int band = 1; band <= 4; ++band) {
      GDALRasterBand* ov = ds->GetRasterBand(band)->GetOverview(static_cast<int>(k));
      if (!ov) return false;
      const int w = std::min(level.cols, ov->GetXSize() - x);
      const int h = std::min(level.rows, ov->GetYSize() - y);
      if (w <= 0 || h <= 0) continue;
      const int channel = band == 4 ? 3 : 3 - band;  // BGRA -> RGBA
      if (ov->RasterIO(GF_Write, x, y, w, h, const_cast<uchar*>(level.data) + channel, w, h,
                       GDT_Byte, 4, static_cast<GSpacing>(level.step[0]), nullptr) != CE_None) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace fleetmap::imaging
