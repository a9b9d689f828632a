#include "planning/survey/sorties.h"

#include <cmath>

#include "planning/survey/plan_timing.h"

namespace fleetmap::planning {
namespace {

using mission::Waypoint;
using mission::WaypointAction;

/// Builds one sortie after another from the flight's survey waypoints.
class SortieBuilder {
 public:
  SortieBuilder(const mission::FlightPlan& flight, const SortieLimits& limits,
                const mission::GeoFrame& frame,
                const std::function<std::vector<mission::Utm>(const mission::Utm&,
                                                              const mission::Utm&)>& route)
      : in_(flight), limits_(limits), frame_(frame), route_(route), landing_(flight.waypoints.back()) {
    out_.push_back(in_.waypoints.front());
    sortie_s_ = LegTimeS(in_, in_.waypoints.front(), in_.waypoints.front());  // the climb
  }

  SortieSplit Build();
  std::vector<Waypoint> Waypoints() const { return out_; }

 private:
  Waypoint Make(const mission::Utm& p, double altitude_m, WaypointAction action, double hold_s) const {
    return mission::MakeWaypoint(frame_, p, altitude_m, action, hold_s);
  }
  /// From `from` (after its hold) to the landing site along the route, at
  /// from's altitude, and down, s.
  double HomeS(const Waypoint& from) const;
  /// Appends the route's corners from the last waypoint to `to`, and
  /// returns their flight time (to the last corner), s.
  double FlyCorners(const mission::Utm& to);
  void EndSortie();
  void StartSortie();
  void DropFrom(size_t i, SortieSplit* split);

  const mission::FlightPlan& in_;
  const SortieLimits& limits_;
  const mission::GeoFrame& frame_;
  const std::function<std::vector<mission::Utm>(const mission::Utm&, const mission::Utm&)>& route_;
  const Waypoint landing_;
  std::vector<Waypoint> out_;
  std::vector<double> sortie_times_;
  double sortie_s_ = 0.0;  ///< since the present sortie's take-off
  int sorties_ = 1;
};

double SortieBuilder::HomeS(const Waypoint& from) const {
  double t = StayS(from);
  Waypoint prev = from;
  std::vector<mission::Utm> corners;
  if (route_) corners = route_(from.utm, landing_.utm);
  for (const mission::Utm& c : corners) {
    const Waypoint next = Make(c, from.altitude_m, WaypointAction::kFly, 0.0);
    t += LegTimeS(in_, prev, next);
    prev = next;
  }
  return t + LegTimeS(in_, prev, landing_);
}

double SortieBuilder::FlyCorners(const mission::Utm& to) {
  double t = 0.0;
  std::vector<mission::Utm> corners;
  if (route_) corners = route_(out_.back().utm, to);
  for (const mission::Utm& c : corners) {
    const Waypoint next = Make(c, out_.back().altitude_m, WaypointAction::kFly, 0.0);
    t += StayS(out_.back()) + LegTimeS(in_, out_.back(), next);
    out_.push_back(next);
  }
  return t;
}

/// Home from the last waypoint, and down for the swap.
void SortieBuilder::EndSortie() {
  const double home_s = HomeS(out_.back());
  FlyCorners(landing_.utm);
  Waypoint land = landing_;
  land.hold_s = limits_.swap_s;
  out_.push_back(land);
  sortie_times_.push_back(sortie_s_ + home_s);
}

/// Up again at the landing site, on a fresh pack.
void SortieBuilder::StartSortie() {
  const Waypoint takeoff = Make(landing_.utm, in_.waypoints.front().altitude_m,
                                WaypointAction::kTakeoff, 0.0);
  sortie_s_ = LegTimeS(in_, out_.back(), takeoff);
  out_.push_back(takeoff);
  ++sorties_;
}

/// The survey from waypoint i on is beyond the packs.
void SortieBuilder::DropFrom(size_t i, SortieSplit* split) {
  const auto& w = in_.waypoints;
  Waypoint prev = out_.back();
  for (size_t k = i; k + 1 < w.size(); ++k) {
    split->photos_dropped += w[k].action == WaypointAction::kPhoto;
    split->time_short_s += StayS(prev) + LegTimeS(in_, prev, w[k]);
    prev = w[k];
  }
}

SortieSplit SortieBuilder::Build() {
  SortieSplit split;
  const auto& w = in_.waypoints;
  size_t i = 1;
  int progress = 0;  // survey waypoints flown in the present sortie
  for (; i + 1 < w.size();) {
    const double leg_s = StayS(out_.back()) + LegTimeS(in_, out_.back(), w[i]);
    if (sortie_s_ + leg_s + HomeS(w[i]) <= limits_.endurance_s) {
      sortie_s_ += leg_s;
      out_.push_back(w[i++]);
      ++progress;
      continue;
    }
    if (progress == 0 || sorties_ >= limits_.batteries) break;  // even a fresh pack cannot
    EndSortie();
    StartSortie();
    sortie_s_ += FlyCorners(w[i].utm);
    progress = 0;
  }
  if (i + 1 < w.size()) {
    DropFrom(i, &split);
    const double home_s = HomeS(out_.back());
    FlyCorners(landing_.utm);
    out_.push_back(landing_);
    sortie_times_.push_back(sortie_s_ + home_s);
  } else {
    sortie_times_.push_back(sortie_s_ + StayS(out_.back()) + LegTimeS(in_, out_.back(), w.back()));
    out_.push_back(w.back());
  }
  split.sorties = sorties_;
  split.sortie_time_s = sortie_times_;
  for (double t : sortie_times_) split.survey_time_s += t;
  return split;
}

}  // namespace

SortieSplit SplitIntoSorties(
    mission::FlightPlan* flight, const SortieLimits& limits, const mission::GeoFrame& frame,
    const std::function<std::vector<mission::Utm>(const mission::Utm&, const mission::Utm&)>& route) {
  if (flight->waypoints.size() < 2) return {};
  SortieBuilder b(*flight, limits, frame, route);
  SortieSplit split = b.Build();
  flight->waypoints = b.Waypoints();
  return split;
}

std::vector<mission::FlightPlan> SortiesOf(const mission::FlightPlan& flight) {
  std::vector<mission::FlightPlan> out;
  mission::FlightPlan part = flight;
  part.waypoints.clear();
  for (size_t i = 0; i < flight.waypoints.size(); ++i) {
    part.waypoints.push_back(flight.waypoints[i]);
    const bool ends = flight.waypoints[i].action == WaypointAction::kLand;
    if (ends || i + 1 == flight.waypoints.size()) {
      if (ends) part.waypoints.back().hold_s = 0.0;
      out.push_back(part);
      part.waypoints.clear();
      part.start_delay_s = 0.0;
    }
  }
  return out;
}

}  // namespace fleetmap::planning
