#include "imaging/check/strip_overlap.h"

#include <cmath>
#include <numbers>

#include "imaging/mosaic/median.h"

namespace fleetmap::imaging {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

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
double CourseDeg(const Photo& a, const Photo& b) {
  const Eigen::Vector2d d = (b.gps - a.gps).head<2>();
  return std::fmod(std::atan2(d.x(), d.y()) / kRadPerDeg + 360.0, 360.0);
}

// Capture-order runs of photos with a footprint, cut where the course
// turns or the step is a gap.
std::vector<Strip> Runs(const PhotoSet& set, const std::vector<std::optional<GroundFootprint>>& fp) {
  std::vector<int> order;
  for (int i : CaptureOrder(set)) {
    if (fp[i]) order.push_back(i);
  }
  std::vector<double> steps;
  for (size_t k = 1; k < order.size(); ++k) {
    steps.push_back((set.photos[order[k]].gps - set.photos[order[k - 1]].gps).head<2>().norm());
  }
  const double usual = steps.empty() ? 0.0 : Median(steps);
  std::vector<Strip> strips;
  for (size_t k = 0; k < order.size(); ++k) {
    const bool gap = k > 0 && steps[k - 1] > kStripGapFactor * usual;
    const double course = k > 0 ? CourseDeg(set.photos[order[k - 1]], set.photos[order[k]]) : 0.0;
    Strip* s = strips.empty() ? nullptr : &strips.back();
    const bool turn = s && s->photos.size() > 1 && TurnDeg(course, s->heading_deg) > kStripTurnDeg;
    if (!s || gap || turn) {
      strips.push_back({{order[k]}, fp[order[k]]->heading_deg});
      continue;
    }
    if (s->photos.size() == 1) s->heading_deg = course;  // the strip's course, from its first step
    s->photos.push_back(order[k]);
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
                 const std::vector<int>& strip_of, int self, Strip* s) {
  std::vector<double> overlap;
  const Eigen::Vector2d ahead = Forward(s->heading_deg);
  for (int a : s->photos) {
    double nearest = INFINITY;
    for (size_t b = 0; b < set.photos.size(); ++b) {
      if (!fp[b] || strip_of[b] == self) continue;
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
    MeasureSide(set, footprints, strip_of, static_cast<int>(s), &strips[s]);
  }
  return strips;
}

}  // namespace fleetmap::imaging
