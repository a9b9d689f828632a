#include "imaging/check/photo_check.h"

#include <chrono>
#include <map>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/stopwatch.h"
#include "core/text_format.h"
#include "imaging/mosaic/median.h"

namespace fleetmap::imaging {
namespace {

// The geotag of a photo of `from` in `to`'s metres (its altitude kept).
void Reproject(const mission::GeoFrame& from, const mission::GeoFrame& to, Photo* p) {
  const mission::Utm u = to.ToUtm(from.ToLatLon(p->gps.head<2>()));
  p->gps.x() = u.x();
  p->gps.y() = u.y();
}

// The ground the footprints span, grown by a pixel.
mission::Box FootprintBox(const std::vector<std::optional<GroundFootprint>>& fp, double gsd_m) {
  mission::Box box{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}};
  for (const auto& f : fp) {
    if (!f) continue;
    for (const Eigen::Vector2d& c : f->corners) {
      box.min = box.min.cwiseMin(c);
      box.max = box.max.cwiseMax(c);
    }
  }
  box.min -= mission::Utm(gsd_m, gsd_m);
  box.max += mission::Utm(gsd_m, gsd_m);
  return box;
}

}  // namespace

constexpr int kMatchWidthPx = 1024;

// The look of each photo as it is decoded, its view for the preview and
// its features for the quick match.
class Probes {
 public:
  ProbeHook Hook() {
    return {[](int width_px) { return AnalysisReduction(width_px); },
            [this](const std::filesystem::path& path, const cv::Mat& bgr, int reduction) {
              Seen(path, bgr, reduction);
            }};
  }
  void Take(const Photo& p, CheckPhotoSet* out) const {
    const auto it = seen_.find(p.path);
    out->looks.push_back(it == seen_.end() ? PhotoLook() : it->second.look);
    out->views.push_back(it == seen_.end() ? cv::Mat() : it->second.view);
    out->features.push_back(it == seen_.end() ? PhotoFeatures() : it->second.features);
  }

 private:
  struct Probe {
    PhotoLook look;
    cv::Mat view;
    PhotoFeatures features;
  };
  void Seen(const std::filesystem::path& path, const cv::Mat& bgr, int reduction) {
    Probe p{MeasureLook(bgr), bgr, {}};
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    // The headings need a few good matches a photo, not the mosaic's
    // precision: features at most kMatchWidthPx wide.
    while (gray.cols > kMatchWidthPx) cv::pyrDown(gray, gray);
    p.features = DetectFeaturesIn(gray, cv::Size2d(bgr.cols * reduction, bgr.rows * reduction),
                                  QuickMatchOptions());
    const double scale = reduction / kPreviewGsdFactor;
    if (scale < 1.0) cv::resize(bgr, p.view, cv::Size(), scale, scale, cv::INTER_AREA);
    std::lock_guard<std::mutex> lock(mutex_);
    seen_[path] = std::move(p);
  }
  std::mutex mutex_;
  std::map<std::filesystem::path, Probe> seen_;
};

CheckPhotoSet LoadCheckPhotos(const std::vector<PhotoFolder>& folders,
                              const std::optional<mission::GeoFrame>& frame,
                              const std::optional<mission::Camera>& fallback_camera) {
  CheckPhotoSet out;
  PhotoSet& all = out.set;
  Probes probes;
  const ProbeHook hook = probes.Hook();
  for (size_t k = 0; k < folders.size(); ++k) {
    const std::filesystem::path& dir = folders[k].images;
    PhotoSet one;
    try {
      one = LoadPhotoSet(dir, fallback_camera, 0.0, {}, folders[k].geo_file, &hook);
    } catch (const Error& e) {
      throw Error(ErrorSource::kCheck, e.message(), e.code());  // the check, not a map, failed
    }
    if (k == 0) all.frame = frame.value_or(one.frame);
    if (!frame && one.frame.epsg() != all.frame.epsg() && k > 0) {
      throw Error(ErrorSource::kCheck,
                  Printable(dir.string(), 400) + ": its photos lie in UTM zone " + one.frame.ZoneName() +
                      ", those of " + Printable(folders[0].images.string(), 400) + " in " +
                      all.frame.ZoneName() + ": check one site's photos at a time");
    }
    for (Photo& p : one.photos) {
      if (one.frame.epsg() != all.frame.epsg()) Reproject(one.frame, all.frame, &p);
      if (folders.size() > 1) p.name = dir.filename().string() + "/" + p.name;
      probes.Take(p, &out);
      all.photos.push_back(std::move(p));
    }
    for (PhotoLeftOut& s : one.skipped) all.skipped.push_back(std::move(s));
    for (std::string& w : one.warnings) all.warnings.push_back(std::move(w));
    all.image_files.insert(all.image_files.end(), one.image_files.begin(), one.image_files.end());
  }
  out.reduction = AnalysisReduction(all.photos.front().width_px);
  return out;
}

PhotoCheck CheckPhotos(const CheckPhotoSet& photos, const Registration& registration,
                       const HeightSource& heights, const QualityLimits& limits) {
  const PhotoSet& set = photos.set;
  PhotoCheck check;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<double> heading = PhotoHeadingsDeg(set);
  for (size_t i = 0; i < set.photos.size(); ++i) {
    if (!set.photos[i].has_heading && i < registration.heading_deg.size() &&
        std::isfinite(registration.heading_deg[i])) {
      heading[i] = registration.heading_deg[i];
    }
  }
  const size_t n = set.photos.size();
  check.footprints.resize(n);
  std::vector<double> gsds;
  for (size_t i = 0; i < n; ++i) {
    check.footprints[i] = FootprintOf(set.photos[i], heading[i], heights.height_m[i]);
    if (check.footprints[i]) gsds.push_back(check.footprints[i]->gsd_m);
  }
  check.strips = FindStrips(set, check.footprints);
  check.quality = JudgeQuality(set, photos.looks, check.footprints, limits);
  check.footprints_s = SecondsSince(t0);
  if (gsds.empty()) return check;
  t0 = std::chrono::steady_clock::now();
  const double gsd = Median(gsds) * kPreviewGsdFactor;
  check.preview = std::make_unique<PreviewMap>(FootprintBox(check.footprints, gsd), gsd);
  cv::parallel_for_(cv::Range(0, static_cast<int>(n)), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      if (!check.footprints[i] || photos.views[i].empty()) continue;
      check.preview->Paint(photos.views[i], *check.footprints[i], set.photos[i].gps.head<2>(), i);
    }
  });
  check.preview_s = SecondsSince(t0);
  return check;
}

}  // namespace fleetmap::imaging
