#include "imaging/mosaic/outputs/mosaic_quality.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <gdal_priv.h>
#include <map>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/input_file.h"

namespace fleetmap::imaging {
ErrorStats Stats(std::vector<double> v) {
  ErrorStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0, sq = 0;
  for (double x : v) {
    sum += x;
    sq += x * x;
  }
  s.mean = sum / v.size();
  s.rms = std::sqrt(sq / v.size());
  s.p95 = v[std::min(v.size() - 1, static_cast<size_t>(0.95 * v.size()))];
  s.max = v.back();
  return s;
}

std::vector<KnownMarker> ReadMarkers(const std::filesystem::path& path) {
  std::vector<KnownMarker> out;
  RequireInputFileIfPresent(path, kMaxSidecarFileBytes, "the markers file", ErrorSource::kMosaic);
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return out;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<std::string> f;
    for (std::string c; std::getline(s, c, ',');) f.push_back(c);
    if (f.size() < 8) continue;
    KnownMarker m;
    m.name = f[0];
    m.control = f[1] == "control";
    try {
      m.utm = Eigen::Vector2d(std::stod(f[2]), std::stod(f[3]));
      m.size_m = std::stod(f[7]);
    } catch (const std::exception&) {
      continue;
    }
    out.push_back(m);
  }
  return out;
}

MosaicQuality MeasureQuality(const std::filesystem::path& mosaic, const OrthoResult& ortho,
                             const std::vector<int>& component,
                             const std::vector<KnownMarker>& markers, double search_m) {
  MosaicQuality q;
  const double gsd = ortho.gsd_m;
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(mosaic.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  std::vector<double> chk, ctl;
  for (const KnownMarker& m : markers) {
    MarkerCheck mc;
    mc.marker = m;
    const int t = std::max(8, static_cast<int>(std::lround(m.size_m / gsd)));
    const int r = static_cast<int>(std::ceil(search_m / gsd)) + t;
    const int cx = static_cast<int>((m.utm.x() - ortho.origin_x) / gsd);
    const int cy = static_cast<int>((ortho.origin_y - m.utm.y()) / gsd);
    const int x0 = cx - r, y0 = cy - r, w = 2 * r + 1;
    if (!ds || x0 < 0 || y0 < 0 || x0 + w > ortho.width_px || y0 + w > ortho.height_px) {
      q.markers.push_back(mc);
      continue;
    }
    cv::Mat rgba(w, w, CV_8UC4);
    if (ds->RasterIO(GF_Read, x0, y0, w, w, rgba.data, w, w, GDT_Byte, 4, nullptr, 4,
                     static_cast<GSpacing>(rgba.step[0]), 1, nullptr) != CE_None) {
      q.markers.push_back(mc);
      continue;
    }
    // A marker the map does not show (no photo saw it) is not found.
    if (rgba.at<cv::Vec4b>(r, r)[3] == 0) {
      q.markers.push_back(mc);
      continue;
    }
    cv::Mat gray;
    cv::cvtColor(rgba, gray, cv::COLOR_RGBA2GRAY);
    // The marker: white where east and north offsets share a sign.
    cv::Mat tmpl(t, t, CV_8U);
    for (int j = 0; j < t; ++j) {
      for (int i = 0; i < t; ++i) {
        const double dx = i + 0.5 - t / 2.0, dn = t / 2.0 - (j + 0.5);
        tmpl.at<uchar>(j, i) = dx * dn > 0 ? 240 : 15;
      }
    }
    cv::Mat score;
    cv::matchTemplate(gray, tmpl, score, cv::TM_CCOEFF_NORMED);
    double best;
    cv::Point at;
    cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
    mc.score = best;
    if (best < 0.5) {
      q.markers.push_back(mc);
      continue;
    }
    std::vector<cv::Point2f> corner{cv::Point2f(at.x + t / 2.0f - 0.5f, at.y + t / 2.0f - 0.5f)};
    cv::cornerSubPix(gray, corner, cv::Size(std::max(2, t / 4), std::max(2, t / 4)),
                     cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 40, 1e-3));
    const double ex = ortho.origin_x + (x0 + corner[0].x + 0.5) * gsd;
    const double ny = ortho.origin_y - (y0 + corner[0].y + 0.5) * gsd;
    mc.found = true;
    mc.error_m = Eigen::Vector2d(ex, ny) - m.utm;
    (m.control ? ctl : chk).push_back(mc.error_m.norm());
    q.markers.push_back(mc);
  }
  q.checkpoints_m = Stats(chk);
  q.control_m = Stats(ctl);

  // Seams: measured while composing.
  std::vector<double> shifts, within;
  for (const SeamSample& s : ortho.seams) {
    if (s.shift_px < 0) continue;
    shifts.push_back(s.shift_px);
    const bool grouped = s.a < static_cast<int>(component.size()) &&
                         s.b < static_cast<int>(component.size());
    if (grouped && component[s.a] == component[s.b]) within.push_back(s.shift_px);
  }
  q.seams_px = Stats(shifts);
  q.seam_samples = static_cast<int>(ortho.seams.size());
  q.seams_within_groups_px = Stats(within);
  return q;
}

}  // namespace fleetmap::imaging
