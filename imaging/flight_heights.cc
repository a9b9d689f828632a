#include "imaging/flight_heights.h"

#include <algorithm>
#include <cmath>

#include "imaging/median.h"
#include "mission/text_format.h"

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

// The running median of the altitudes of the photos in `seq` (capture
// order) that are not left out, centred on each photo of `seq`.
std::vector<double> RunningMedian(const std::vector<int>& seq, const std::vector<HeightClues>& photos,
                                  const std::vector<std::string>& left_out) {
  std::vector<double> kept;    // altitudes of the kept photos, in order
  std::vector<size_t> centre;  // each photo's place among them
  for (int i : seq) {
    centre.push_back(kept.size());
    if (left_out[i].empty()) kept.push_back(photos[i].altitude_m);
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
    for (double h : photos[i].scale_heights_m) {
      if (h > 0 && std::isfinite(h)) votes.push_back(h);
    }
  }
  if (votes.empty()) return f;
  f.known = true;
  f.survey_height_m = Median(votes);
  // The altitudes in capture order: a photo far below or above the running
  // median of its neighbours' is not a survey photo. Again without those
  // found, since the climb's own photos pull the median at the start.
  std::vector<int> seq;
  for (int i : order) {
    if (photos[i].has_altitude && f.left_out[i].empty()) seq.push_back(i);
  }
  std::vector<double> level;
  for (int round = 0; round < 3 && !seq.empty(); ++round) {
    level = RunningMedian(seq, photos, f.left_out);
    bool changed = false;
    for (size_t s = 0; s < seq.size(); ++s) {
      const int i = seq[s];
      const double h = photos[i].altitude_m - level[s] + f.survey_height_m;
      if (f.left_out[i].empty() && FarFromSurvey(h, f.survey_height_m)) {
        f.left_out[i] = Reason(h, f.survey_height_m, "its altitude against its neighbours'");
        changed = true;
      }
    }
    if (!changed) break;
  }
  // The ground, in the altitudes' datum at the flight's median level, and
  // each photo's drift from that level.
  std::vector<double> kept_level, grounds;
  for (size_t s = 0; s < seq.size(); ++s) {
    if (f.left_out[seq[s]].empty()) kept_level.push_back(level[s]);
  }
  const double median_level = Median(kept_level);
  for (size_t s = 0; s < seq.size(); ++s) f.drift_m[seq[s]] = level[s] - median_level;
  if (!kept_level.empty()) {
    const auto [lo, hi] = std::minmax_element(kept_level.begin(), kept_level.end());
    f.altitude_drift_m = *hi - *lo;
  }
  for (size_t i = 0; i < n; ++i) {
    if (!f.left_out[i].empty() || !photos[i].has_altitude) continue;
    for (double h : photos[i].scale_heights_m) {
      if (h > 0 && std::isfinite(h)) grounds.push_back(photos[i].altitude_m - f.drift_m[i] - h);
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
