#include "imaging/check/photo_quality.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/text_format.h"
#include "imaging/mosaic/median.h"

namespace fleetmap::imaging {
namespace {

// Photo i's peers: the kPeers photos taken nearest it in time by its
// camera at about its ground resolution (within kSimilarGsdFactor). A
// field's texture, the camera's noise and the light all change from one
// flight to another, and from one height to another, but not between
// neighbours on a strip.
constexpr int kPeers = 14;
constexpr double kSimilarGsdFactor = 1.1;

bool Peers(const PhotoSet& set, const std::vector<std::optional<GroundFootprint>>& fp, int i,
           int j) {
  if (set.photos[j].camera_key != set.photos[i].camera_key) return false;
  if (!fp[i] || !fp[j]) return true;
  return fp[j]->gsd_m <= fp[i]->gsd_m * kSimilarGsdFactor &&
         fp[j]->gsd_m * kSimilarGsdFactor >= fp[i]->gsd_m;
}

// The median of `values` over each photo's peers and itself.
std::vector<double> MedianOfPeers(const PhotoSet& set, const std::vector<double>& values,
                                  const std::vector<PhotoLook>& looks,
                                  const std::vector<std::optional<GroundFootprint>>& fp) {
  const std::vector<int> order = CaptureOrder(set);
  const int n = static_cast<int>(order.size());
  std::vector<double> out(set.photos.size(), 0.0);
  for (int k = 0; k < n; ++k) {
    const int i = order[k];
    std::vector<double> peers = {values[i]};
    for (int step = 1; step < n && static_cast<int>(peers.size()) <= kPeers; ++step) {
      for (int at : {k - step, k + step}) {
        if (at < 0 || at >= n || !looks[order[at]].decoded || !Peers(set, fp, i, order[at])) continue;
        peers.push_back(values[order[at]]);
      }
    }
    out[i] = Median(peers);
  }
  return out;
}

void FlagLook(const PhotoLook& look, const QualityLimits& limits, PhotoQuality* q) {
  if (!look.decoded) {
    q->flags.push_back({"undecodable", "its image data cannot be decoded"});
    return;
  }
  if (q->sharpness_ratio < limits.blur_ratio) {
    q->flags.push_back({"blurred", "sharpness " + Fixed(q->sharpness_ratio, 2) +
                       " of its neighbours' median (under " + Fixed(limits.blur_ratio, 2) + ")"});
  }
  if (q->level_ratio < limits.dark_ratio || look.clipped_low > limits.clipped_fraction) {
    q->flags.push_back({"dark", "median level " + Fixed(look.median_level_dn, 0) + " DN, " +
                       Fixed(q->level_ratio, 2) + " of its neighbours'; " +
                       Fixed(look.clipped_low * 100, 1) + " % of pixels at " +
                       std::to_string(kClipLowDn) + " DN or less"});
  }
  if (q->level_ratio > limits.bright_ratio || look.clipped_high > limits.clipped_fraction) {
    q->flags.push_back({"bright", "median level " + Fixed(look.median_level_dn, 0) + " DN, " +
                       Fixed(q->level_ratio, 2) + " of its neighbours'; " +
                       Fixed(look.clipped_high * 100, 1) + " % of pixels at " +
                       std::to_string(kClipHighDn) + " DN or more"});
  }
}

void FlagGeometry(const Photo& p, const std::optional<GroundFootprint>& f,
                  const QualityLimits& limits, PhotoQuality* q) {
  if (!f) {
    q->flags.push_back({"no_footprint", "it sees the horizon: no ground footprint"});
    return;
  }
  if (f->tilt_deg > limits.max_tilt_deg) {
    q->flags.push_back({"tilted", "tilted " + Fixed(f->tilt_deg, 1) + " degrees from the vertical (over " +
                       Fixed(limits.max_tilt_deg, 0) + ")"});
  }
  if (p.has_speed && p.exposure_time_s > 0 && f->gsd_m > 0) {
    q->motion_blur_px = p.speed_mps * p.exposure_time_s / f->gsd_m;
    if (q->motion_blur_px > limits.max_motion_blur_px) {
      q->flags.push_back({"motion_blur", "motion blur " + Fixed(q->motion_blur_px, 1) + " px (" +
                         Fixed(p.speed_mps, 1) + " m/s x 1/" +
                         Fixed(1.0 / p.exposure_time_s, 0) + " s at " + Fixed(f->gsd_m * 100, 1) +
                         " cm per pixel; over " + Fixed(limits.max_motion_blur_px, 1) + " px)"});
    }
  }
}

// The later of two photos taken at one spot, one after the other (a
// hover, a double trigger) or at the same second (a copy), repeats the
// earlier; a later strip over the same ground does not.
void FlagDuplicates(const PhotoSet& set, const std::vector<std::optional<GroundFootprint>>& fp,
                    const QualityLimits& limits, std::vector<PhotoQuality>* q) {
  const std::vector<int> order = CaptureOrder(set);
  for (size_t b = 1; b < order.size(); ++b) {
    const int j = order[b];
    if (!fp[j]) continue;
    const double side = std::min((fp[j]->corners[1] - fp[j]->corners[0]).norm(),
                                 (fp[j]->corners[2] - fp[j]->corners[1]).norm());
    for (size_t a = 0; a < b; ++a) {
      const int i = order[a];
      const Photo &pi = set.photos[i], &pj = set.photos[j];
      const bool together = a + 1 == b || (!pi.capture_time.empty() && pi.capture_time == pj.capture_time);
      const double apart_m = (pi.gps - pj.gps).norm();
      if (!together || apart_m >= limits.duplicate_fraction * side) continue;
      (*q)[j].duplicate_of = i;
      (*q)[j].flags.push_back({"duplicate", "a duplicate of " + Printable(pi.name) + ", taken " +
                                                Fixed(apart_m, 2) + " m from it"});
      break;
    }
  }
}

}  // namespace

int AnalysisReduction(int width_px) {
  int r = 1;
  while (r < 8 && width_px / (2 * r) >= kAnalysisWidthPx) r *= 2;
  return r;
}

PhotoLook MeasureLook(const cv::Mat& bgr) {
  PhotoLook look;
  if (bgr.empty()) return look;
  cv::Mat grey, half, quarter, lap_half, lap_quarter;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  // One octave's energy against the next: blur takes the first away,
  // while the share of the photo that has texture changes both alike. The
  // finest octave is left out: there the camera's noise, and what JPEG
  // leaves of it in a dark photo, outweighs the field's texture.
  cv::pyrDown(grey, half);
  cv::pyrDown(half, quarter);
  cv::Laplacian(half, lap_half, CV_32F);
  cv::Laplacian(quarter, lap_quarter, CV_32F);
  cv::Scalar m, fine, coarse;
  cv::meanStdDev(lap_half, m, fine);
  cv::meanStdDev(lap_quarter, m, coarse);
  look.decoded = true;
  look.sharpness = coarse[0] > 1e-3 ? (fine[0] * fine[0]) / (coarse[0] * coarse[0]) : 0.0;
  int hist[256] = {0};
  for (int r = 0; r < grey.rows; ++r) {
    const uchar* row = grey.ptr<uchar>(r);
    for (int c = 0; c < grey.cols; ++c) ++hist[row[c]];
  }
  const double n = static_cast<double>(grey.total());
  double seen = 0;
  look.median_level_dn = -1;
  for (int v = 0; v < 256; ++v) {
    seen += hist[v];
    if (look.median_level_dn < 0 && seen >= n / 2) look.median_level_dn = v;
    if (v <= kClipLowDn) look.clipped_low += hist[v] / n;
    if (v >= kClipHighDn) look.clipped_high += hist[v] / n;
  }
  return look;
}

std::vector<PhotoQuality> JudgeQuality(const PhotoSet& set, const std::vector<PhotoLook>& looks,
                                       const std::vector<std::optional<GroundFootprint>>& footprints,
                                       const QualityLimits& limits) {
  const size_t n = set.photos.size();
  std::vector<double> sharp(n), level(n);
  for (size_t i = 0; i < n; ++i) {
    sharp[i] = looks[i].sharpness;
    level[i] = looks[i].median_level_dn;
  }
  const std::vector<double> sharp_median = MedianOfPeers(set, sharp, looks, footprints);
  const std::vector<double> level_median = MedianOfPeers(set, level, looks, footprints);
  std::vector<PhotoQuality> q(n);
  for (size_t i = 0; i < n; ++i) {
    if (sharp_median[i] > 0) q[i].sharpness_ratio = sharp[i] / sharp_median[i];
    if (level_median[i] > 0) q[i].level_ratio = level[i] / level_median[i];
    FlagLook(looks[i], limits, &q[i]);
    FlagGeometry(set.photos[i], footprints[i], limits, &q[i]);
  }
  FlagDuplicates(set, footprints, limits, &q);
  return q;
}

}  // namespace fleetmap::imaging
