#include "imaging/check/registration.h"

#include <cmath>
#include <numbers>

#include "core/stopwatch.h"
#include "imaging/mosaic/bundle/initial_poses.h"
#include "imaging/mosaic/median.h"

namespace fleetmap::imaging {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// The weighted circular mean of (angle rad, weight), as a compass heading
// of the image top; NaN for none. ENU yaw is from east, counter-clockwise.
double HeadingOf(const std::vector<std::pair<double, double>>& votes) {
  double c = 0, s = 0;
  for (auto [a, w] : votes) {
    c += w * std::cos(a);
    s += w * std::sin(a);
  }
  if (votes.empty() || std::hypot(c, s) < 1e-9) return NAN;
  return std::fmod(90.0 - std::atan2(s, c) * kDegPerRad + 720.0, 360.0);
}

}  // namespace

MosaicOptions QuickMatchOptions() {
  MosaicOptions o;
  o.max_features = 1500;
  o.guided_features = 600;
  return o;
}

Registration RegisterPhotos(const PhotoSet& set, const std::vector<PhotoFeatures>& features) {
  const auto t0 = std::chrono::steady_clock::now();
  const MosaicOptions o = QuickMatchOptions();
  const std::vector<PhotoPair> pairs = MatchPairs(features, CandidatePairs(set, o), o);
  const bundle::PairVotes votes = bundle::VotesFromPairs(set, pairs);
  Registration r;
  r.pairs = static_cast<int>(pairs.size());
  for (size_t i = 0; i < set.photos.size(); ++i) {
    r.heading_deg.push_back(HeadingOf(votes.yaw[i]));
    r.height_m.push_back(votes.heights[i].empty() ? NAN : Median(votes.heights[i]));
  }
  r.time_s = SecondsSince(t0);
  return r;
}

}  // namespace fleetmap::imaging
