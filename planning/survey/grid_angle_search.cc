#include "planning/survey/grid_angle_search.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "planning/slab_geometry.h"

namespace fleetmap::planning {

namespace {

constexpr double kQuarterTurnRad = std::numbers::pi / 2;
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kSameAngleRad = 1e-3;  ///< angles closer than this are one
constexpr int kRefinedAngles = 2;       ///< coarse angles refined round
constexpr int kRefineSteps = 10;        ///< a step refined into this many
constexpr int kSearchedPlans = 4;       ///< searched angles planned in full

double Fold(double a) {
  a = std::fmod(a, kQuarterTurnRad);
  return a < 0 ? a + kQuarterTurnRad : a;
}

/// Distance between two folded angles, a quarter turn round, rad.
double AngleApart(double a, double b) {
  const double d = std::abs(Fold(a) - Fold(b));
  return std::min(d, kQuarterTurnRad - d);
}

bool Near(const std::vector<double>& angles, double a, double apart_rad) {
  return std::any_of(angles.begin(), angles.end(),
                     [&](double b) { return AngleApart(a, b) < apart_rad; });
}

/// The scores that photograph as much as the best (within kSameQos),
/// soonest done first.
std::vector<AngleScore> Ranked(const std::vector<AngleScore>& all) {
  double best_qos = 0.0;
  for (const AngleScore& e : all) {
    if (std::isfinite(e.done_s)) best_qos = std::max(best_qos, e.qos);
  }
  std::vector<AngleScore> kept;
  for (const AngleScore& e : all) {
    if (std::isfinite(e.done_s) && e.qos >= best_qos - kSameQos) kept.push_back(e);
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const AngleScore& a, const AngleScore& b) { return a.done_s < b.done_s; });
  return kept;
}

/// The first `count` angles of `ranked` at least `apart_rad` from each other
/// and from `taken`.
std::vector<double> BestApart(const std::vector<AngleScore>& ranked, int count, double apart_rad,
                              std::vector<double> taken) {
  std::vector<double> out;
  for (const AngleScore& e : ranked) {
    if (static_cast<int>(out.size()) == count) break;
    if (Near(taken, e.angle_rad, apart_rad)) continue;
    out.push_back(e.angle_rad);
    taken.push_back(e.angle_rad);
  }
  return out;
}

}  // namespace

std::vector<double> CandidateGridAngles(const mission::Field& field,
                                        const std::vector<mission::Polygon>& flyable) {
  std::vector<double> angles{0.0, LongAxisAngle(flyable)};
  const double perimeter = field.PerimeterM();
  for (size_t i = 0; i < field.boundary.size(); ++i) {
    const mission::Utm e = field.boundary[(i + 1) % field.boundary.size()] - field.boundary[i];
    if (e.norm() > 0.1 * perimeter) angles.push_back(std::atan2(e.y(), e.x()));
  }
  for (double& a : angles) a = Fold(a);
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(),
                           [](double a, double b) { return std::abs(a - b) < kSameAngleRad; }),
               angles.end());
  return angles;
}

AngleSearch SearchGridAngles(const std::vector<double>& field_angles_rad, double step_deg,
                             const AngleScorer& score) {
  AngleSearch s;
  s.to_plan_rad = field_angles_rad;
  s.field_angles = s.to_plan_rad.size();
  if (step_deg <= 0) return s;
  for (double a : s.to_plan_rad) s.scored.push_back(score(a));
  const double step_rad = step_deg * kDegToRad;
  const int steps = static_cast<int>(std::ceil(kQuarterTurnRad / step_rad - 1e-9));
  for (int k = 0; k < steps; ++k) {
    if (!Near(s.to_plan_rad, k * step_rad, kSameAngleRad)) s.scored.push_back(score(k * step_rad));
  }
  // Round the best few, two steps apart, every tenth of a step to half a
  // step either side.
  for (double c : BestApart(Ranked(s.scored), kRefinedAngles, 2 * step_rad, {})) {
    for (int j = -kRefineSteps / 2; j <= kRefineSteps / 2; ++j) {
      const double a = Fold(c + j * step_rad / kRefineSteps);
      if (j != 0 && !Near(s.to_plan_rad, a, kSameAngleRad)) s.scored.push_back(score(a));
    }
  }
  const std::vector<double> best =
      BestApart(Ranked(s.scored), kSearchedPlans, step_rad * (1 - 1e-6), s.to_plan_rad);
  s.to_plan_rad.insert(s.to_plan_rad.end(), best.begin(), best.end());
  return s;
}

}  // namespace fleetmap::planning
