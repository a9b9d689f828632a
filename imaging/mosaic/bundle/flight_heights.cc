#include "imaging/mosaic/bundle/flight_heights.h"

#include <algorithm>
#include <cmath>

#include "imaging/mosaic/median.h"
#include "core/text_format.h"

namespace fleetmap::imaging {
namespace {

constexpr int kHalfWindow = 7;  // running median over 15 photos

bool FarFromSurvey(double h, double survey) {
  return !(h > survey / kSurveyHeightFactor && h < survey * kSurveyHeightFactor);
}

std::string Reason(double h, double survey, const char* from) {
  return "taken " + Fixed(h, 1) + " m above the ground (" + from + "), against the survey's " +
         Fixed(survey, 1) + " m: a photo of the climb, the descent or another flight";
}

// The running median of `value` (NaN: none) over the photos of `seq`
// (capture order) that are not left out, centred on each photo of `seq`.
std::vector<double> RunningMedian(const std::vector<int>& seq, const std::vector<double>& value,
                                  const std::vector<std::string>& left_out) {
  std::vector<double> kept;    // values of the kept photos, in order
  std::vector<size_t> centre;  // each photo's place among them
  for (int i : seq) {
    centre.push_back(kept.size());
    if (left_out[i].empty() && std::isfinite(value[i])) kept.push_back(value[i]);
  }
  std::vector<double> out(seq.size(), NAN);
  if (kept.empty()) return out;
  for (size_t s = 0; s < seq.size(); ++s) {
    const size_t c = std::min(centre[s], kept.size() - 1);
    const size_t lo = c >= kHalfWindow ? c - kHalfWindow : 0;
    const size_t hi = std::min(kept.size(), c + kHalfWindow + 1);
    out[s] = Median(std::vector<double>(kept.begin() + static_cast<long>(lo),
                                          kept.begin() + static_cast<long>(hi)));
  }
  return out;
}

// A photo's usable image-scale heights (positive, finite).
std::vector<double> ScaleHeights(const HeightClues& c) {
  std::vector<double> h;
  for (double v : c.scale_heights_m) {
    if (v > 0 && std::isfinite(v)) h.push_back(v);
  }
  return h;
}

// Their median; NaN without one.
double ScaleHeight(const HeightClues& c) {
  const std::vector<double> h = ScaleHeights(c);
  return h.empty() ? NAN : Median(h);
}

// A photo's image-scale height when its pairs agree on it: at least two,
// all within 25 % of their median (one pair matched wrongly gives a scale
// far off). NaN otherwise.
double AgreedScaleHeight(const HeightClues& c) {
  const std::vector<double> h = ScaleHeights(c);
  if (h.size() < 2) return NAN;
  const double m = Median(h);
  for (double v : h) {
    if (v > 1.25 * m || v < m / 1.25) return NAN;
  }
  return m;
}

// Each photo's height above the ground, for the layer test: its own image
// scale where its pairs agree on one (GPS altitude noise does not enter
// it), else its altitude less the running median of the ground beneath its
// neighbours (altitude less image scale). NaN when neither is known.
std::vector<double> OwnHeights(const std::vector<HeightClues>& photos, const std::vector<int>& seq,
                               const std::vector<double>& ground,
                               const std::vector<std::string>& left_out) {
  const std::vector<double> level = RunningMedian(seq, ground, left_out);
  std::vector<double> h(photos.size(), NAN);
  for (size_t s = 0; s < seq.size(); ++s) {
    const double scale = AgreedScaleHeight(photos[seq[s]]);
    h[seq[s]] = std::isfinite(scale) ? scale : photos[seq[s]].altitude_m - level[s];
    if (!(h[seq[s]] > 0)) h[seq[s]] = NAN;
  }
  return h;
}

// The heights of the photos of `seq` that fly in one of the survey's
// layers: shared, within kLayerFactor, by at least max(kLayerPhotos, 10 %)
// of the photos. A fleet flies several layers at once; the climb and the
// descent leave a few photos at heights of their own.
std::vector<double> LayerHeights(const std::vector<int>& seq, const std::vector<double>& h) {
  constexpr double kLayerFactor = 1.25;
  constexpr size_t kLayerPhotos = 8;
  std::vector<double> sorted;
  for (int i : seq) {
    if (std::isfinite(h[i])) sorted.push_back(h[i]);
  }
  std::sort(sorted.begin(), sorted.end());
  const size_t enough = std::max(kLayerPhotos, sorted.size() / 10);
  std::vector<double> layers;
  for (double v : sorted) {
    const auto lo = std::lower_bound(sorted.begin(), sorted.end(), v / kLayerFactor);
    const auto hi = std::upper_bound(sorted.begin(), sorted.end(), v * kLayerFactor);
    if (static_cast<size_t>(hi - lo) >= enough) layers.push_back(v);
  }
  return layers;  // sorted
}

// With layers: a photo far (kSurveyHeightFactor) from the nearest photo of
// every layer is not a survey photo.
void LeaveOutByLayers(const std::vector<int>& seq, const std::vector<double>& h,
                      const std::vector<double>& layers, FlightHeights* f) {
  for (int i : seq) {
    if (!f->left_out[i].empty() || !std::isfinite(h[i])) continue;
    const auto above = std::lower_bound(layers.begin(), layers.end(), h[i]);
    double nearest = above == layers.end() ? layers.back() : *above;
    if (above != layers.begin() && h[i] / *(above - 1) < nearest / h[i]) nearest = *(above - 1);
    if (FarFromSurvey(h[i], nearest)) {
      f->left_out[i] = "taken " + Fixed(h[i], 1) +
                       " m above the ground, far from every height the survey was flown at "
                       "(nearest " + Fixed(nearest, 1) +
                       " m): a photo of the climb, the descent or another flight";
    }
  }
}

// Without layers: a photo far below or above the running median of its
// neighbours' altitudes is not a survey photo. Again without those found,
// since the climb's own photos pull the median at the start.
void LeaveOutByNeighbours(const std::vector<HeightClues>& photos, const std::vector<int>& seq,
                          const std::vector<double>& altitude, FlightHeights* f) {
  for (int round = 0; round < 3 && !seq.empty(); ++round) {
    const std::vector<double> level = RunningMedian(seq, altitude, f->left_out);
    bool changed = false;
    for (size_t s = 0; s < seq.size(); ++s) {
      const int i = seq[s];
      const double h = photos[i].altitude_m - level[s] + f->survey_height_m;
      if (f->left_out[i].empty() && FarFromSurvey(h, f->survey_height_m)) {
        f->left_out[i] = Reason(h, f->survey_height_m, "its altitude against its neighbours'");
        changed = true;
      }
    }
    if (!changed) break;
  }
}

}  // namespace

FlightHeights EstimateHeights(const std::vector<HeightClues>& photos, const std::vector<int>& order) {
  const size_t n = photos.size();
  FlightHeights f;
  f.height_m.assign(n, NAN);
  f.drift_m.assign(n, 0.0);
  f.left_out.assign(n, "");
  // The drone's own height above take-off, where it has one, tells the
  // climb and the descent apart best.
  std::vector<double> relative, votes;
  for (size_t i = 0; i < n; ++i) {
    if (photos[i].has_relative_altitude) relative.push_back(photos[i].relative_altitude_m);
  }
  const double survey_relative = Median(relative);
  for (size_t i = 0; i < n; ++i) {
    if (photos[i].has_relative_altitude && relative.size() >= 3 &&
        FarFromSurvey(photos[i].relative_altitude_m, survey_relative)) {
      f.left_out[i] = Reason(photos[i].relative_altitude_m, survey_relative, "its relative altitude");
    }
    if (!f.left_out[i].empty()) continue;
    for (double h : ScaleHeights(photos[i])) votes.push_back(h);
  }
  if (votes.empty()) return f;
  f.known = true;
  f.survey_height_m = Median(votes);
  // The photos with an altitude, in capture order.
  std::vector<int> seq;
  for (int i : order) {
    if (photos[i].has_altitude && f.left_out[i].empty()) seq.push_back(i);
  }
  std::vector<double> altitude(n, NAN), ground(n, NAN);
  for (size_t i = 0; i < n; ++i) {
    if (!photos[i].has_altitude) continue;
    altitude[i] = photos[i].altitude_m;
    ground[i] = photos[i].altitude_m - ScaleHeight(photos[i]);
  }
  // A fleet's layers interleave in time, so the neighbours' altitudes say
  // little there: where the heights form layers, each photo is judged by
  // the nearest.
  const std::vector<double> own = OwnHeights(photos, seq, ground, f.left_out);
  const std::vector<double> layers = LayerHeights(seq, own);
  if (layers.empty()) {
    LeaveOutByNeighbours(photos, seq, altitude, &f);
  } else {
    LeaveOutByLayers(seq, own, layers, &f);
  }
  // The drift: the ground that each photo's altitude less its image-scale
  // height puts beneath it, as a running median in capture order. It stays
  // level over a fleet's altitude layers, interleaved in time, where the
  // altitudes themselves jump, and follows a consumer GPS's drift.
  const std::vector<double> level = RunningMedian(seq, ground, f.left_out);
  std::vector<double> kept_level, grounds;
  for (size_t s = 0; s < seq.size(); ++s) {
    if (f.left_out[seq[s]].empty() && std::isfinite(level[s])) kept_level.push_back(level[s]);
  }
  if (!kept_level.empty()) {  // else no kept photo with an altitude has a scale: no drift known
    const double median_level = Median(kept_level);
    for (size_t s = 0; s < seq.size(); ++s) f.drift_m[seq[s]] = level[s] - median_level;
    const auto [lo, hi] = std::minmax_element(kept_level.begin(), kept_level.end());
    f.altitude_drift_m = *hi - *lo;
  }
  for (size_t i = 0; i < n; ++i) {
    if (!f.left_out[i].empty() || !photos[i].has_altitude) continue;
    for (double h : ScaleHeights(photos[i])) {
      grounds.push_back(photos[i].altitude_m - f.drift_m[i] - h);
    }
  }
  f.ground_z_m = grounds.empty() ? 0.0 : Median(grounds);
  for (size_t i = 0; i < n; ++i) {
    if (!f.left_out[i].empty()) continue;
    f.height_m[i] = photos[i].has_altitude && !grounds.empty()
                        ? photos[i].altitude_m - f.drift_m[i] - f.ground_z_m
                        : f.survey_height_m;
  }
  return f;
}

}  // namespace fleetmap::imaging
