#include "imaging/check/strip_overlap.h"

#include <cmath>
#include <numbers>

#include "imaging/mosaic/median.h"

namespace fleetmap::imaging {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
// Photos of one altitude layer: ground resolutions within this factor.
constexpr double kSameLayerGsdFactor = 1.1;

// The unit ground vector of a compass heading (east, north).
Eigen::Vector2d Forward(double heading_deg) {
  return {std::sin(heading_deg * kRadPerDeg), std::cos(heading_deg * kRadPerDeg)};
}

double TurnDeg(double a_deg, double b_deg) {
  return std::fabs(std::remainder(a_deg - b_deg, 360.0));
}

// The footprint's extent along the unit ground vector `d`, m.
double ExtentAlong(const GroundFootprint& f, const Eigen::Vector2d& d) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Eigen::Vector2d& c : f.corners) {
    lo = std::min(lo, c.dot(d));
    hi = std::max(hi, c.dot(d));
  }
  return hi - lo;
}

// Clockwise from north, degrees, of the step from a to b.
double CourseDeg(const Photo& a, const Photo& b) { return CompassDeg((b.gps - a.gps).head<2>()); }

// The usual step along a strip, m: the median distance from each photo to
// the nearest of the few taken after it (several vehicles' photos are
// interleaved in time, each its own next among them).
constexpr int kLookAhead = 4;
double UsualStepM(const PhotoSet& set, const std::vector<int>& order) {
  std::vector<double> steps;
  for (size_t k = 0; k + 1 < order.size(); ++k) {
    double best = INFINITY;
    for (size_t j = k + 1; j < order.size() && j <= k + kLookAhead; ++j) {
      const double d = (set.photos[order[j]].gps - set.photos[order[k]].gps).head<2>().norm();
      if (d > 0.0) best = std::min(best, d);
    }
    if (std::isfinite(best)) steps.push_back(best);
  }
  return steps.empty() ? 0.0 : Median(steps);
}

// Each photo, in capture order, goes on with the strip whose last photo is
// nearest, within kStripGapFactor usual steps and on its course; else it
// starts a strip. Vehicles flying at once, their photos interleaved in
// time, each keep their own strips.
std::vector<Strip> Runs(const PhotoSet& set, const std::vector<std::optional<GroundFootprint>>& fp) {
  std::vector<int> order;
  for (int i : CaptureOrder(set)) {
    if (fp[i]) order.push_back(i);
  }
  const double reach = kStripGapFactor * UsualStepM(set, order);
  std::vector<Strip> strips;
  for (int i : order) {
    Strip* best = nullptr;
    double best_d = reach;
    for (Strip& s : strips) {
      const Photo& last = set.photos[s.photos.back()];
      const double d = (set.photos[i].gps - last.gps).head<2>().norm();
      if (d > best_d || d <= 0.0) continue;
      if (s.photos.size() > 1 && TurnDeg(CourseDeg(last, set.photos[i]), s.heading_deg) > kStripTurnDeg) continue;
      best = &s;
      best_d = d;
    }
    if (!best) {
      strips.push_back({{i}, fp[i]->heading_deg});
      continue;
    }
    // The strip's course, from its first step.
    if (best->photos.size() == 1) best->heading_deg = CourseDeg(set.photos[best->photos[0]], set.photos[i]);
    best->photos.push_back(i);
  }
  return strips;
}

void MeasureFront(const PhotoSet& set, const std::vector<std::optional<GroundFootprint>>& fp,
                  Strip* s) {
  std::vector<double> overlap;
  for (size_t k = 1; k < s->photos.size(); ++k) {
    const int a = s->photos[k - 1], b = s->photos[k];
    const Eigen::Vector2d d = (set.photos[b].gps - set.photos[a].gps).head<2>();
    s->length_m += d.norm();
    const Eigen::Vector2d ahead = Forward(s->heading_deg);
    overlap.push_back(1.0 - std::fabs(d.dot(ahead)) / ExtentAlong(*fp[a], ahead));
  }
  s->front_overlap_median = overlap.empty() ? NAN : Median(overlap);
  s->front_overlap_min = overlap.empty() ? NAN : *std::min_element(overlap.begin(), overlap.end());
}

void MeasureSide(const PhotoSet& set, const std::vector<std::optional<GroundFootprint>>& fp,
                 const std::vector<int>& strip_of, int self, std::vector<Strip>* strips) {
  Strip* s = &(*strips)[self];
  std::vector<double> overlap;
  const Eigen::Vector2d ahead = Forward(s->heading_deg);
  for (int a : s->photos) {
    double nearest = INFINITY;
    for (size_t b = 0; b < set.photos.size(); ++b) {
      if (!fp[b] || strip_of[b] < 0 || strip_of[b] == self) continue;
      // Beside it: a parallel strip (either way) of the same layer.
      const double course = (*strips)[strip_of[b]].heading_deg;
      if (std::min(TurnDeg(course, s->heading_deg), TurnDeg(course + 180.0, s->heading_deg)) >
              kStripTurnDeg ||
          std::max(fp[b]->gsd_m, fp[a]->gsd_m) > kSameLayerGsdFactor * std::min(fp[b]->gsd_m, fp[a]->gsd_m)) {
        continue;
      }
      const Eigen::Vector2d d = (set.photos[b].gps - set.photos[a].gps).head<2>();
      if (std::fabs(d.dot(ahead)) > ExtentAlong(*fp[a], ahead) / 2) continue;
      nearest = std::min(nearest, std::fabs(d.x() * ahead.y() - d.y() * ahead.x()));
    }
    const Eigen::Vector2d across(ahead.y(), -ahead.x());
    if (std::isfinite(nearest)) overlap.push_back(1.0 - nearest / ExtentAlong(*fp[a], across));
  }
  s->side_overlap_median = overlap.empty() ? NAN : Median(overlap);
}

}  // namespace

std::vector<Strip> FindStrips(const PhotoSet& set,
                              const std::vector<std::optional<GroundFootprint>>& footprints) {
  std::vector<Strip> strips = Runs(set, footprints);
  std::vector<int> strip_of(set.photos.size(), -1);
  for (size_t s = 0; s < strips.size(); ++s) {
    for (int i : strips[s].photos) strip_of[i] = static_cast<int>(s);
  }
  for (size_t s = 0; s < strips.size(); ++s) {
    MeasureFront(set, footprints, &strips[s]);
    MeasureSide(set, footprints, strip_of, static_cast<int>(s), &strips);
  }
  return strips;
}

}  // namespace fleetmap::imaging
