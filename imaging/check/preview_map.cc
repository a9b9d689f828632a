#include "imaging/check/preview_map.h"

#include <cmath>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "imaging/gdal_output.h"

namespace fleetmap::imaging {
namespace {

// A preview is small: no more than this many pixels a side.
constexpr int kMaxPreviewSidePx = 20000;
constexpr int kPreviewBlockPx = 256;

}  // namespace

PreviewMap::PreviewMap(const mission::Box& box, double gsd_m) : box_(box), gsd_m_(gsd_m) {
  gsd_m_ = std::max({gsd_m, box.WidthM() / kMaxPreviewSidePx, box.HeightM() / kMaxPreviewSidePx});
  const int w = std::max(1, static_cast<int>(std::ceil(box.WidthM() / gsd_m_)));
  const int h = std::max(1, static_cast<int>(std::ceil(box.HeightM() / gsd_m_)));
  image_ = cv::Mat::zeros(h, w, CV_8UC3);
  painted_ = cv::Mat::zeros(h, w, CV_8U);
  distance_ = cv::Mat(h, w, CV_32F, cv::Scalar(INFINITY));
  owner_ = cv::Mat(h, w, CV_32S, cv::Scalar(-1));
}

void PreviewMap::Paint(const cv::Mat& bgr, const GroundFootprint& footprint,
                       const Eigen::Vector2d& nadir, int photo) {
  if (bgr.empty()) return;
  std::vector<cv::Point2f> src = {{0.f, 0.f},
                                  {static_cast<float>(bgr.cols), 0.f},
                                  {static_cast<float>(bgr.cols), static_cast<float>(bgr.rows)},
                                  {0.f, static_cast<float>(bgr.rows)}};
  std::vector<cv::Point2f> dst(4);
  for (int k = 0; k < 4; ++k) {
    dst[k] = {static_cast<float>((footprint.corners[k].x() - box_.min.x()) / gsd_m_),
              static_cast<float>((box_.max.y() - footprint.corners[k].y()) / gsd_m_)};
  }
  const cv::Rect roi = cv::boundingRect(dst) & cv::Rect(0, 0, image_.cols, image_.rows);
  if (roi.empty()) return;
  for (cv::Point2f& p : dst) p -= cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
  const cv::Mat h = cv::getPerspectiveTransform(src, dst);
  cv::Mat warped, mask;
  cv::warpPerspective(bgr, warped, h, roi.size(), cv::INTER_AREA);
  cv::warpPerspective(cv::Mat(bgr.size(), CV_8U, cv::Scalar(255)), mask, h, roi.size(),
                      cv::INTER_NEAREST);
  const double nx = (nadir.x() - box_.min.x()) / gsd_m_ - roi.x;
  const double ny = (box_.max.y() - nadir.y()) / gsd_m_ - roi.y;
  std::lock_guard<std::mutex> lock(mutex_);
  for (int r = 0; r < roi.height; ++r) {
    for (int c = 0; c < roi.width; ++c) {
      if (!mask.at<uchar>(r, c)) continue;
      const float d = static_cast<float>(std::hypot(c + 0.5 - nx, r + 0.5 - ny));
      float& best = distance_.at<float>(r + roi.y, c + roi.x);
      int& owner = owner_.at<int>(r + roi.y, c + roi.x);
      if (d > best || (d == best && owner >= 0 && owner < photo)) continue;
      best = d;
      owner = photo;
      image_.at<cv::Vec3b>(r + roi.y, c + roi.x) = warped.at<cv::Vec3b>(r, c);
      painted_.at<uchar>(r + roi.y, c + roi.x) = 255;
    }
  }
}

void PreviewMap::WriteCog(const std::filesystem::path& path, const std::string& wkt) const {
  GDALAllRegister();
  const std::filesystem::path tmp = path.parent_path() / ("." + path.filename().string() + ".rows.tif");
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  std::unique_ptr<GDALDataset> ds(gtiff->Create(tmp.c_str(), image_.cols, image_.rows, 4, GDT_Byte,
                                                TiledOptions(kPreviewBlockPx).List()));
  if (!ds) FailRaster(tmp, "cannot create the preview map");
  double gt[6] = {box_.min.x(), gsd_m_, 0.0, box_.max.y(), 0.0, -gsd_m_};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromWkt(wkt.c_str());
  ds->SetSpatialRef(&srs);
  std::vector<cv::Mat> channels;
  cv::split(image_, channels);  // B, G, R
  const cv::Mat bands[4] = {channels[2], channels[1], channels[0], painted_};
  const GDALColorInterp interp[4] = {GCI_RedBand, GCI_GreenBand, GCI_BlueBand, GCI_AlphaBand};
  for (int b = 0; b < 4; ++b) {
    GDALRasterBand* band = ds->GetRasterBand(b + 1);
    band->SetColorInterpretation(interp[b]);
    cv::Mat plane = bands[b].isContinuous() ? bands[b] : bands[b].clone();
    if (band->RasterIO(GF_Write, 0, 0, plane.cols, plane.rows, plane.data, plane.cols, plane.rows,
                       GDT_Byte, 0, 0, nullptr) != CE_None) {
      FailRaster(tmp, "cannot write the preview map");
    }
  }
  CPLStringList copt = CogOptions("DEFLATE", kPreviewBlockPx, false);
  CopyToCog(std::move(ds), tmp, path, copt, "cannot write the preview map");
}

}  // namespace fleetmap::imaging
