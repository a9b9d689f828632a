#include "planning/survey/plan_timing.h"

#include <algorithm>
#include <cmath>

namespace fleetmap::planning {
namespace {

using mission::WaypointAction;

double HorizontalM(const mission::Waypoint& a, const mission::Waypoint& b) {
  return (b.utm - a.utm).norm();
}
double ClimbS(double height_m) {
  return mission::TrapezoidTimeS(height_m, mission::kClimbSpeedMps, mission::kVerticalAccelMps2);
}
double DescentS(double height_m) {
  return mission::TrapezoidTimeS(height_m, mission::kDescentSpeedMps,
                                 mission::kVerticalAccelMps2);
}
double CruiseS(const mission::FlightPlan& plan, double distance_m) {
  return mission::TrapezoidTimeS(distance_m, plan.speed_mps, plan.accel_mps2);
}

Eigen::Vector3d At(const mission::Waypoint& w, double altitude_m) {
  return {w.utm.x(), w.utm.y(), altitude_m};
}

/// Where the vehicle is `dt` into the leg from `a` to `b` (0 <= dt <=
/// LegTimeS): linear in time within each part of the leg.
Eigen::Vector3d InLeg(const mission::FlightPlan& plan, const mission::Waypoint& a,
                      const mission::Waypoint& b, double dt) {
  auto lerp = [](const Eigen::Vector3d& p, const Eigen::Vector3d& q, double f) {
    return p + std::clamp(f, 0.0, 1.0) * (q - p);
  };
  if (b.action == WaypointAction::kTakeoff) {
    const double climb = ClimbS(b.altitude_m);
    return lerp(At(b, 0.0), At(b, b.altitude_m), climb > 0 ? dt / climb : 1.0);
  }
  const double cruise = CruiseS(plan, HorizontalM(a, b));
  if (b.action == WaypointAction::kLand) {
    if (dt <= cruise) return lerp(At(a, a.altitude_m), At(b, a.altitude_m), cruise > 0 ? dt / cruise : 1.0);
    const double descent = DescentS(a.altitude_m);
    return lerp(At(b, a.altitude_m), At(b, 0.0), descent > 0 ? (dt - cruise) / descent : 1.0);
  }
  const double leg = LegTimeS(plan, a, b);
  return lerp(At(a, a.altitude_m), At(b, b.altitude_m), leg > 0 ? dt / leg : 1.0);
}

}  // namespace

double StayS(const mission::Waypoint& w) {
  return w.hold_s + (w.action == WaypointAction::kPhoto ? kPhotoSettleS : 0.0);
}

double LegTimeS(const mission::FlightPlan& plan, const mission::Waypoint& from,
                const mission::Waypoint& to) {
  if (to.action == WaypointAction::kTakeoff) return ClimbS(to.altitude_m);
  const double cruise = CruiseS(plan, HorizontalM(from, to));
  if (to.action == WaypointAction::kLand) return cruise + DescentS(from.altitude_m);
  return cruise + ClimbS(std::abs(to.altitude_m - from.altitude_m));
}

std::vector<double> WaypointTimesS(const mission::FlightPlan& plan) {
  std::vector<double> times;
  const auto& w = plan.waypoints;
  if (w.empty()) return times;
  double t = plan.start_delay_s + ClimbS(w[0].altitude_m);
  times.push_back(t);
  for (size_t i = 1; i < w.size(); ++i) {
    t += StayS(w[i - 1]) + LegTimeS(plan, w[i - 1], w[i]);
    times.push_back(t);
  }
  return times;
}

double LowerBoundS(const mission::FlightPlan& plan, double spacing_m, double endurance_s) {
  const auto& w = plan.waypoints;
  double stays_s = 0.0, out_s = INFINITY, back_s = INFINITY, altitude_m = 0.0;
  int photos = 0;
  for (const mission::Waypoint& p : w) {
    if (p.action != WaypointAction::kPhoto) continue;
    ++photos;
    altitude_m = std::max(altitude_m, p.altitude_m);
    stays_s += StayS(p);
    out_s = std::min(out_s, CruiseS(plan, HorizontalM(w.front(), p)));
    back_s = std::min(back_s, CruiseS(plan, HorizontalM(p, w.back())));
  }
  if (photos == 0) return 0.0;
  const double one_sortie_s = ClimbS(altitude_m) + out_s + stays_s +
                              (photos - 1) * CruiseS(plan, spacing_m) + back_s +
                              DescentS(altitude_m);
  // Each sortie beyond the first flies home from a photo, lands, climbs and
  // flies back to a photo: n sorties of at most one pack each.
  const double extra_s = DescentS(altitude_m) + ClimbS(altitude_m) + 2 * back_s;
  if (endurance_s <= extra_s || one_sortie_s <= endurance_s) return one_sortie_s;
  const double sorties = std::ceil((one_sortie_s - extra_s) / (endurance_s - extra_s) - 1e-9);
  return one_sortie_s + (sorties - 1) * extra_s;
}

double PlannedDurationS(const mission::FlightPlan& plan) {
  const std::vector<double> t = WaypointTimesS(plan);
  return t.empty() ? 0.0 : t.back() + StayS(plan.waypoints.back()) - plan.start_delay_s;
}

PlannedTrack::PlannedTrack(const mission::FlightPlan& plan)
    : plan_(plan), times_(WaypointTimesS(plan)) {}

Eigen::Vector3d PlannedTrack::At(double t_s) {
  const auto& w = plan_.waypoints;
  if (w.empty()) return Eigen::Vector3d::Zero();
  // The vehicle waits on the ground below the first waypoint, then climbs.
  if (t_s <= plan_.start_delay_s) return planning::At(w[0], 0.0);
  if (t_s <= times_[0]) {
    const double climb = times_[0] - plan_.start_delay_s;
    return planning::At(w[0], w[0].altitude_m * (climb > 0 ? (t_s - plan_.start_delay_s) / climb : 1.0));
  }
  for (; leg_ < w.size(); ++leg_) {
    if (t_s <= times_[leg_]) break;
  }
  if (leg_ >= w.size()) {
    return planning::At(w.back(), w.back().action == WaypointAction::kLand ? 0.0 : w.back().altitude_m);
  }
  const mission::Waypoint& from = w[leg_ - 1];
  const double leave = times_[leg_ - 1] + StayS(from);
  if (t_s <= leave) return planning::At(from, from.action == WaypointAction::kLand ? 0.0 : from.altitude_m);
  return InLeg(plan_, from, w[leg_], t_s - leave);
}

}  // namespace fleetmap::planning
