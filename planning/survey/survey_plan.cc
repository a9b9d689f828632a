#include "planning/survey/survey_plan.h"

#include <algorithm>
#include <numeric>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "mission/plane_geometry.h"
#include "core/text_format.h"
#include "planning/coverage/decomposition.h"
#include "planning/survey/detour.h"
#include "planning/survey/grid_angle_search.h"
#include "planning/slab_geometry.h"
#include "planning/survey/sorties.h"

namespace fleetmap::planning {

namespace {

using mission::Utm;
using mission::Waypoint;
using mission::WaypointAction;

/// Nearest cell of `cells` to `p`.
int NearestCell(const Grid& g, const std::vector<int>& cells, const Utm& p) {
  int best = cells.front();
  double d = std::numeric_limits<double>::infinity();
  for (int c : cells) {
    const double dc = (g.Center(c) - p).squaredNorm();
    if (dc < d) {
      d = dc;
      best = c;
    }
  }
  return best;
}

std::string CellList(const Grid& g, const std::vector<int>& cells) {
  std::string s;
  for (size_t i = 0; i < cells.size() && i < 4; ++i) s += (i ? "," : "") + g.CellName(cells[i]);
  if (cells.size() > 4) s += ",... (" + std::to_string(cells.size()) + " cells)";
  return s;
}

/// How close two planned flights may come: the distance, and the
/// distance left after the navigation margins.
struct Approach {
  double nominal_m = std::numeric_limits<double>::infinity();
  double with_margin_m = std::numeric_limits<double>::infinity();
  double at_s = 0.0;  ///< when the one with the margins is least
};

/// A flight's planned positions every kSampleS from its own start delay of
/// zero; a delay shifts it by whole samples (delays are multiples of 5 s).
constexpr double kSampleS = 0.5;
std::vector<Eigen::Vector3d> Sampled(const mission::FlightPlan& f) {
  mission::FlightPlan undelayed = f;
  undelayed.start_delay_s = 0.0;
  std::vector<Eigen::Vector3d> out;
  const double end = PlannedDurationS(undelayed);
  PlannedTrack track(undelayed);
  for (double t = 0; t <= end; t += kSampleS) out.push_back(track.At(t));
  return out;
}

/// Flown timing drifts from the plan's (settling, wind): by up to 2.5 % of
/// the elapsed time on the shipped fields. Two flights are compared at
/// every pair of moments this far apart, s.
double TimingSlackS(double t_s) { return 5.0 + 0.03 * t_s; }

/// Closest approach of two planned flights, within the timing slack;
/// parked vehicles (on the ground) do not count. Stops at the first
/// approach with the margins below `enough_m` (0: never).
Approach PairSeparation(const std::vector<Eigen::Vector3d>& a, double a_delay_s,
                        const std::vector<Eigen::Vector3d>& b, double b_delay_s, double b_speed_mps,
                        const GridOptions& o, double enough_m = 0.0) {
  // b moves at most this far between two samples: where it is farther than
  // that from a, the samples it cannot close the gap in are skipped.
  const double b_step_m = std::max(b_speed_mps, mission::kClimbSpeedMps) * kSampleS;
  Approach best;
  const long shift_a = std::lround(a_delay_s / kSampleS), shift_b = std::lround(b_delay_s / kSampleS);
  const double across_margin_m = o.SeparationMarginM(), up_margin_m = o.VerticalMarginM();
  // Compared squared: the closest approach's square root is taken once.
  double best_sq = std::numeric_limits<double>::infinity();
  const double enough_sq = enough_m * enough_m;
  for (long i = 0; i < static_cast<long>(a.size()); ++i) {
    const Eigen::Vector3d& pa = a[i];
    if (pa.z() < 0.5) continue;
    const long k = i + shift_a;  // fleet clock, in samples
    const long w = std::lround(TimingSlackS(k * kSampleS) / kSampleS);
    const long j0 = std::max(0L, k - w - shift_b);
    const long j1 = std::min(static_cast<long>(b.size()) - 1, k + w - shift_b);
    const long same = k - shift_b;  // b at the same moment
    if (same >= 0 && same < static_cast<long>(b.size()) && b[same].z() >= 0.5) {
      best.nominal_m = std::min(best.nominal_m, (pa - b[same]).norm());
    }
    for (long j = j0; j <= j1; ++j) {
      const Eigen::Vector3d& pb = b[j];
      if (pb.z() < 0.5) continue;
      const double apart_m = (pa - pb).head<2>().norm();
      const double across = std::max(0.0, apart_m - across_margin_m);
      const double up = std::max(0.0, std::abs(pa.z() - pb.z()) - up_margin_m);
      const double d_sq = across * across + up * up;
      if (d_sq < best_sq) {
        best_sq = d_sq;
        best.with_margin_m = std::sqrt(d_sq);
        best.at_s = k * kSampleS;
        if (d_sq < enough_sq) return best;
      }
      const double spare_m = apart_m - across_margin_m - o.min_separation_m;
      if (spare_m > 2.0 * b_step_m) j += static_cast<long>(spare_m / b_step_m) - 1;
    }
  }
  return best;
}

/// The fleet's done time once take-offs are delayed in `order`, each in
/// steps of 5 s until it keeps min_separation_m from those before it after
/// the navigation margins and within the timing slack; sets the delays.
double DelayInOrder(std::vector<VehiclePlan>& plans,
                    const std::vector<std::vector<Eigen::Vector3d>>& sampled,
                    const std::vector<size_t>& order, const GridOptions& o) {
  constexpr double kStepS = 5.0, kMaxDelayS = 1800.0;
  double done_s = 0.0;
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t i = order[k];
    for (double delay = 0.0; delay <= kMaxDelayS; delay += kStepS) {
      plans[i].flight.start_delay_s = delay;
      bool clear = true;
      for (size_t e = 0; e < k && clear; ++e) {
        const size_t j = order[e];
        clear = PairSeparation(sampled[i], delay, sampled[j], plans[j].flight.start_delay_s,
                               plans[j].flight.speed_mps, o, o.min_separation_m)
                    .with_margin_m >= o.min_separation_m;
      }
      if (clear) break;
    }
    done_s = std::max(done_s, plans[i].flight.start_delay_s + plans[i].flight_time_s);
  }
  return done_s;
}

/// Delays take-offs (DelayInOrder) in fleet order and with the longest
/// flight first, keeping the order that is done sooner: a long flight that
/// waits for a short one delays the fleet by its wait (La Mancha: 180 s),
/// and the other order loses where the short flights then wait longer.
/// Vehicles sharing a site take off in turn. Returns the closest approach
/// that remains.
Approach Deconflict(std::vector<VehiclePlan>& plans, const GridOptions& o, std::string* where) {
  std::vector<std::vector<Eigen::Vector3d>> sampled;
  for (const VehiclePlan& p : plans) sampled.push_back(Sampled(p.flight));
  std::vector<size_t> fleet_order(plans.size());
  std::iota(fleet_order.begin(), fleet_order.end(), size_t{0});
  std::vector<size_t> longest_first = fleet_order;
  std::stable_sort(longest_first.begin(), longest_first.end(), [&](size_t a, size_t b) {
    return plans[a].flight_time_s > plans[b].flight_time_s;
  });
  if (longest_first != fleet_order) {
    const double longest_first_s = DelayInOrder(plans, sampled, longest_first, o);
    std::vector<double> delays_s;
    for (const VehiclePlan& p : plans) delays_s.push_back(p.flight.start_delay_s);
    if (longest_first_s < DelayInOrder(plans, sampled, fleet_order, o)) {
      for (size_t i = 0; i < plans.size(); ++i) plans[i].flight.start_delay_s = delays_s[i];
    }
  } else {
    DelayInOrder(plans, sampled, fleet_order, o);
  }
  auto apart = [&](size_t i, size_t j) {
    return PairSeparation(sampled[i], plans[i].flight.start_delay_s, sampled[j],
                          plans[j].flight.start_delay_s, plans[j].flight.speed_mps, o, 0.0);
  };
  Approach best;
  for (size_t i = 0; i < plans.size(); ++i) {
    for (size_t j = i + 1; j < plans.size(); ++j) {
      const Approach d = apart(i, j);
      best.nominal_m = std::min(best.nominal_m, d.nominal_m);
      if (d.with_margin_m < best.with_margin_m) {
        best.with_margin_m = d.with_margin_m;
        best.at_s = d.at_s;
        *where = plans[i].id + " and " + plans[j].id + " near t = " + Fixed(d.at_s, 1) + " s";
      }
    }
  }
  return best;
}

}  // namespace

std::vector<double> LayerAltitudesM(const std::vector<double>& asked_m, double step_m,
                                    std::vector<int>* order) {
  order->resize(asked_m.size());
  std::iota(order->begin(), order->end(), 0);
  std::stable_sort(order->begin(), order->end(),
                   [&](int a, int b) { return asked_m[a] < asked_m[b]; });
  std::vector<double> layer = asked_m;
  for (size_t k = 1; k < order->size(); ++k) {
    layer[(*order)[k]] = std::max(layer[(*order)[k]], layer[(*order)[k - 1]] + step_m);
  }
  return layer;
}

namespace {

/// The participants (fleet indices) and the grid's inputs: the flyable
/// field, the zones, the shares, and the cell size from the footprints.
GridInputs GridInputsOf(const mission::Mission& mission, const NegotiationResult& negotiation,
                        const GridOptions& options, std::vector<int>* members) {
  GridInputs in;
  in.flyable = mission.field.Flyable();
  for (const auto& z : mission.field.no_fly) in.no_fly.push_back(z.ring);
  in.strips = options.separation == Separation::kStrips;
  in.max_cells = options.max_cells;
  in.cell_w_m = in.cell_h_m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < negotiation.shares.size(); ++i) {
    if (!negotiation.shares[i].participated) continue;
    members->push_back(static_cast<int>(i));
    in.shares.push_back(negotiation.shares[i].area);
    const mission::Footprint f = mission.fleet[i].FootprintM();
    in.cell_w_m = std::min(in.cell_w_m, f.width_m * (1.0 - options.side_overlap));
    in.cell_h_m = std::min(in.cell_h_m, f.height_m * (1.0 - options.front_overlap));
  }
  if (options.mode == GridMode::kFixed) {
    in.fixed_rows = options.rows;
    in.fixed_cols = options.cols;
  }
  return in;
}

/// How `angle_deg: auto` compares its grids' plans (PickPlan).
constexpr double kSameDoneShare = 0.02;  ///< finishing this much later is as soon

/// The plan to keep of those on the candidate grids: of the plans that
/// photograph as much of the field as the best (QoS within kSameQos: a grid
/// at another angle can put more cells under the security strips; Mendoza's
/// angles give 88.6 to 91.9 %) and drop the fewest photos for want of
/// packs, those that have the fleet done about as soon as the soonest
/// (within kSameDoneShare, start delays included), and of those the one
/// with the fewest turns, then the soonest done. Ties: the first. Under
/// `objective: turns` the fewest turns of all, then the soonest done.
size_t PickPlan(const std::vector<SurveyPlan>& plans, const CoverageOptions& coverage) {
  const double same_done_share = coverage.objective == CoverageObjective::kTurns
                                     ? std::numeric_limits<double>::infinity()
                                     : kSameDoneShare;
  auto dropped = [](const SurveyPlan& s) {
    int n = 0;
    for (const VehiclePlan& v : s.vehicles) n += v.photos_dropped;
    return n;
  };
  double best_qos = 0.0;
  for (const SurveyPlan& s : plans) best_qos = std::max(best_qos, s.qos);
  std::vector<size_t> keep;
  for (size_t i = 0; i < plans.size(); ++i) {
    if (plans[i].qos >= best_qos - kSameQos) keep.push_back(i);
  }
  int fewest_dropped = std::numeric_limits<int>::max();
  for (size_t i : keep) fewest_dropped = std::min(fewest_dropped, dropped(plans[i]));
  double soonest = std::numeric_limits<double>::infinity();
  for (size_t i : keep) {
    if (dropped(plans[i]) == fewest_dropped) soonest = std::min(soonest, FleetDoneS(plans[i]));
  }
  size_t pick = keep.front();
  bool have = false;
  for (size_t i : keep) {
    const SurveyPlan& s = plans[i];
    if (dropped(s) != fewest_dropped || FleetDoneS(s) > soonest * (1 + same_done_share)) continue;
    if (!have || s.total_turns < plans[pick].total_turns ||
        (s.total_turns == plans[pick].total_turns && FleetDoneS(s) < FleetDoneS(plans[pick]))) {
      pick = i;
      have = true;
    }
  }
  return pick;
}

/// The searched angles' plans that are not done as soon as the field's own
/// angles' best (within kSameDoneShare): the search is for a faster plan,
/// and one that photographs a point more of the field by flying half as
/// long again would otherwise win on QoS (Mendoza at 49.5 degrees).
void DropSlowerSearchedPlans(const std::vector<bool>& searched, std::vector<SurveyPlan>* plans) {
  double soonest_field = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < plans->size(); ++k) {
    if (!searched[k]) soonest_field = std::min(soonest_field, FleetDoneS((*plans)[k]));
  }
  if (!std::isfinite(soonest_field)) return;
  std::vector<SurveyPlan> kept;
  for (size_t k = 0; k < plans->size(); ++k) {
    if (!searched[k] || FleetDoneS((*plans)[k]) <= soonest_field * (1 + kSameDoneShare)) {
      kept.push_back(std::move((*plans)[k]));
    }
  }
  *plans = std::move(kept);
}

/// The cell counts of eq. 14, and whether photos across a strip overlap.
void CountCells(const GridOptions& options, SurveyPlan* out) {
  const Grid& g = out->grid;
  out->security_cells = g.Count(CellState::kSecurity);
  // Photo centres on the two sides of a one-cell strip are two cells apart:
  // their footprints, a cell / (1 - overlap) long, overlap only when the
  // overlap is above one half.
  const double least_overlap = std::min(options.front_overlap, options.side_overlap);
  if (out->security_cells > 0 && options.mode == GridMode::kFootprint && least_overlap <= 0.5) {
    out->warnings.push_back(
        "photos on the two sides of a security strip may not overlap (front_overlap " +
        Fixed(options.front_overlap, 2) + ", side_overlap " + Fixed(options.side_overlap, 2) +
        "; across a one-cell strip they overlap only above 0.5), so the map may not tie "
        "the vehicles' blocks together and then places them by GPS alone; "
        "grid.separation: altitude flies no strips");
  }
  out->no_fly_cells = g.Count(CellState::kNoFly);
  out->target_cells = g.Count(CellState::kTarget) + out->security_cells;
}

/// Each vehicle's flown altitude: its own, or its layer (grid.separation:
/// altitude), the layers a separation and the vertical margin apart.
std::vector<double> FlownAltitudes(const mission::Mission& mission, const std::vector<int>& members,
                                   const GridOptions& options, std::vector<std::string>* warnings) {
  std::vector<double> altitude(mission.fleet.size());
  for (size_t i = 0; i < mission.fleet.size(); ++i) altitude[i] = mission.fleet[i].altitude_m;
  if (options.separation != Separation::kAltitude) return altitude;
  const double step = LayerStepM(options);
  std::vector<double> asked;
  for (int vi : members) asked.push_back(altitude[vi]);
  std::vector<int> order;
  const std::vector<double> layer = LayerAltitudesM(asked, step, &order);
  for (int k : order) {
    const int vi = members[k];
    if (layer[k] == asked[k]) continue;
    warnings->push_back(mission.fleet[vi].id + " flies at " + Fixed(layer[k], 1) +
                        " m instead of " + Fixed(asked[k], 1) + " m to keep its own altitude layer " +
                        Fixed(step, 1) + " m from the next");
    altitude[vi] = layer[k];
  }
  const int top = order.empty() ? -1 : members[order.back()];
  const double top_m = top < 0 ? 0.0 : altitude[top];
  if (top_m > mission::kMaxAltitudeM) {
    throw Error(ErrorSource::kPlan, "altitude layers " + Fixed(step, 1) + " m apart put " +
                                mission.fleet[top].id + " at " + Fixed(top_m, 1) +
                                " m, above the " + Fixed(mission::kMaxAltitudeM, 0) +
                                " m that fleetmap plans for; fly fewer vehicles, a smaller "
                                "grid.layer_spacing_m, or grid.separation: strips");
  }
  return altitude;
}

/// Appends waypoints to one flight so that every leg keeps clear of the
/// no-fly zones: where the straight line does not, plain waypoints at the
/// survey altitude lead around them.
class LegBuilder {
 public:
  LegBuilder(const mission::Mission& mission, const mission::Vehicle& v,
             const std::vector<Obstacle>& obstacles, double margin_m, VehiclePlan* plan)
      : frame_(mission.frame), v_(v), obstacles_(obstacles), margin_m_(margin_m), plan_(plan),
        from_("its take-off site '" + v.takeoff.name + "'") {}

  void FlyTo(const Utm& p, double alt, WaypointAction action, double hold, const std::string& to);

 private:
  [[noreturn]] void NoWay(const Utm& p, const std::string& to, const std::string& blocking) const;

  const mission::GeoFrame& frame_;
  const mission::Vehicle& v_;
  const std::vector<Obstacle>& obstacles_;
  double margin_m_;
  VehiclePlan* plan_;
  std::string from_;
};

void LegBuilder::NoWay(const Utm& p, const std::string& to, const std::string& blocking) const {
  const Utm here = plan_->flight.waypoints.back().utm;
  for (const Obstacle& o : obstacles_) {
    for (const auto& [end, name] : {std::pair{here, from_}, std::pair{p, to}}) {
      if (mission::InsideRing(end, o.ring)) {
        throw Error(ErrorSource::kPlan, v_.id + ": " + name + " is inside the no-fly zone '" + o.name + "'");
      }
    }
  }
  throw Error(ErrorSource::kPlan, v_.id + ": no way from " + from_ + " to " + to +
                              " keeps clear of the no-fly zone '" + blocking +
                              "' (grid.no_fly_margin_m = " + Fixed(margin_m_, 1) + " m)");
}

void LegBuilder::FlyTo(const Utm& p, double alt, WaypointAction action, double hold,
                       const std::string& to) {
  mission::FlightPlan& f = plan_->flight;
  std::string blocking;
  const auto via = Detour(f.waypoints.back().utm, p, obstacles_, margin_m_, &blocking);
  if (!via) NoWay(p, to, blocking);
  for (const Utm& c : *via) {
    f.waypoints.push_back(mission::MakeWaypoint(frame_, c, plan_->altitude_m, WaypointAction::kFly, 0.0));
    ++plan_->detour_waypoints;
  }
  f.waypoints.push_back(mission::MakeWaypoint(frame_, p, alt, action, hold));
  from_ = to;
}

/// The parts of a vehicle's sub-area, nearest first from where it is; for
/// each, the coverage path and its waypoints.
void CoverParts(const Grid& g, const std::vector<std::vector<int>>& parts,
                const mission::Vehicle& v, const CoverageOptions& coverage, LegBuilder* legs,
                VehiclePlan* plan) {
  Utm pos = v.takeoff.utm;
  std::vector<char> done(parts.size(), 0);
  for (size_t k = 0; k < parts.size(); ++k) {
    size_t next = 0;
    double best = std::numeric_limits<double>::infinity();
    for (size_t p = 0; p < parts.size(); ++p) {
      if (done[p]) continue;
      const double d = (g.Center(NearestCell(g, parts[p], pos)) - pos).norm();
      if (d < best) {
        best = d;
        next = p;
      }
    }
    done[next] = 1;
    // The goal is where the vehicle goes afterwards.
    Utm exit = v.landing.utm;
    double exit_d = std::numeric_limits<double>::infinity();
    for (size_t p = 0; p < parts.size(); ++p) {
      if (done[p]) continue;
      const Utm c = g.Center(NearestCell(g, parts[p], g.Center(parts[next].front())));
      const double d = (c - g.Center(parts[next].front())).norm();
      if (d < exit_d) {
        exit_d = d;
        exit = c;
      }
    }
    CoverageProblem problem{&g, parts[next], pos, exit, v.speed_mps};
    std::string why;
    CellPath path = PlanCoverage(problem, coverage, &why);
    plan->boustrophedon_turns += MakeSweepPlanner()->Plan(problem, coverage).turns;
    std::vector<char> shot(g.state.size(), 0);
    for (int c : path.cells) {
      const bool first = !shot[c];
      shot[c] = 1;
      legs->FlyTo(g.Center(c), plan->altitude_m, first ? WaypointAction::kPhoto : WaypointAction::kFly,
                  first ? coverage.photo_hold_s : 0.0, "cell " + g.CellName(c));
    }
    pos = g.Center(path.cells.back());
    plan->cells += static_cast<int>(parts[next].size());
    plan->turns += path.turns;
    plan->revisits += path.revisits;
    plan->reasons.push_back(why);
    plan->parts.push_back(std::move(path));
  }
}

/// The planners that won, the sorties the packs need, and the estimates.
void Summarise(const mission::Mission& mission, const mission::Vehicle& v,
               const GridOptions& options, const SurveyLimits& limits, VehiclePlan* plan,
               std::vector<std::string>* warnings) {
  plan->search_complete = !plan->parts.empty();
  std::string planners;
  for (const CellPath& p : plan->parts) {
    plan->search_complete = plan->search_complete && p.search_complete;
    if (planners.find(p.planner) == std::string::npos) {
      planners += (planners.empty() ? "" : "+") + p.planner;
    }
  }
  plan->planner = planners.empty() ? "none" : planners;
  SortieLimits packs;
  packs.endurance_s = plan->endurance_s;
  packs.batteries = v.batteries;
  packs.swap_s = limits.battery_swap_s;
  const SortieSplit split = SplitIntoSorties(
      &plan->flight, packs, mission.frame,
      DetourRoute(ObstaclesOf(mission.field), options.no_fly_margin_m));
  plan->sorties = split.sorties;
  plan->sortie_time_s = split.sortie_time_s;
  plan->flight_time_s = split.survey_time_s;
  plan->photos_dropped = split.photos_dropped;
  plan->time_short_s = split.time_short_s;
  plan->path_length_m = plan->flight.LengthM();
  if (split.sorties > 1) {
    warnings->push_back(v.id + " flies its share in " + std::to_string(split.sorties) +
                        " sorties of its " + std::to_string(v.batteries) + " batteries");
  }
}

/// One participant's coverage plan and flight plan.
VehiclePlan PlanVehicle(const mission::Mission& mission, const Grid& g, int member, int vi,
                        double altitude_m, const GridOptions& options,
                        const CoverageOptions& coverage, const SurveyLimits& limits,
                        std::vector<std::string>* warnings) {
  const auto tv = std::chrono::steady_clock::now();
  const mission::Vehicle& v = mission.fleet[vi];
  VehiclePlan plan;
  plan.id = v.id;
  plan.altitude_m = altitude_m;
  plan.endurance_s = v.EnduranceS(limits.reserve_fraction);
  plan.batteries = v.batteries;
  const std::vector<std::vector<int>> parts = FloodFill(g, [&](int i) {
    return g.state[i] == CellState::kTarget && g.owner[i] == member;
  });
  if (parts.empty()) warnings->push_back(v.id + " has no cell to photograph in its share");
  if (parts.size() > 1) {
    std::string list;
    for (size_t p = 0; p < parts.size(); ++p) list += (p ? "; " : "") + CellList(g, parts[p]);
    warnings->push_back(v.id + ": its sub-area is in " + std::to_string(parts.size()) +
                        " parts that cannot be reached from each other (" + list +
                        "); they are joined by transit flights");
  }
  mission::FlightPlan& f = plan.flight;
  f.vehicle_id = v.id;
  f.speed_mps = v.speed_mps;
  f.accel_mps2 = limits.accel_mps2;
  // Cells are footprint width along u and height along v: face along v.
  f.yaw_rad = g.angle_rad + std::numbers::pi / 2;
  f.waypoints.push_back(
      mission::MakeWaypoint(mission.frame, v.takeoff.utm, plan.altitude_m, WaypointAction::kTakeoff, 0.0));
  const std::vector<Obstacle> obstacles = ObstaclesOf(mission.field);
  LegBuilder legs(mission, v, obstacles, options.no_fly_margin_m, &plan);
  CoverParts(g, parts, v, coverage, &legs, &plan);
  legs.FlyTo(v.landing.utm, 0.0, WaypointAction::kLand, 0.0,
             "its landing site '" + v.landing.name + "'");
  Summarise(mission, v, options, limits, &plan, warnings);
  plan.lower_bound_s =
      LowerBoundS(plan.flight, std::min(g.cell_w_m, g.cell_h_m), plan.endurance_s);
  plan.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count();
  return plan;
}

/// QoS as planned (eq. 14): the cells the plans photograph, less those
/// beyond the packs. None at all is an error.
void PlannedQos(const mission::Mission& mission, SurveyPlan* out) {
  for (const VehiclePlan& v : out->vehicles) {
    out->sampled_cells += v.cells - v.photos_dropped;
    out->total_turns += v.turns;
    out->total_boustrophedon_turns += v.boustrophedon_turns;
  }
  out->qos = out->target_cells > 0
                 ? static_cast<double>(out->sampled_cells) / out->target_cells
                 : 0.0;
  if (out->target_cells > 0 && out->sampled_cells == 0) {
    throw Error(ErrorSource::kPlan,
                "the plans photograph none of the field's " + std::to_string(out->target_cells) +
                    " target cells (QoS 0 %): " + std::to_string(out->security_cells) +
                    " of them are security strips between " +
                    std::to_string(mission.fleet.size()) +
                    " vehicles' shares; fly fewer vehicles, or grid.separation: altitude");
  }
}

/// Start delays that keep every pair apart; what cannot be flown safely is
/// an error.
void Separate(const GridOptions& options, SurveyPlan* out) {
  if (out->vehicles.size() < 2) return;
  std::string where;
  const Approach closest = Deconflict(out->vehicles, options, &where);
  out->min_separation_m = closest.nominal_m;
  out->min_separation_with_margin_m = closest.with_margin_m;
  for (const VehiclePlan& v : out->vehicles) {
    if (v.flight.start_delay_s > 0) {
      out->warnings.push_back(v.id + " takes off " + Fixed(v.flight.start_delay_s, 0) +
                              " s after the fleet's start to keep clear of the others");
    }
  }
  if (closest.with_margin_m < options.min_separation_m) {
    throw Error(ErrorSource::kPlan,
                "planned flights come within " + Fixed(closest.with_margin_m, 1) +
                    " m of each other once the navigation margins (grid.separation_margin_m = " +
                    Fixed(options.SeparationMarginM(), 1) + " m, grid.vertical_margin_m = " +
                    Fixed(options.VerticalMarginM(), 1) + " m) are taken off (" + where +
                    "), closer than grid.min_separation_m = " + Fixed(options.min_separation_m, 1) +
                    " m; fly fewer vehicles, or separate them (grid.separation: strips or "
                    "altitude, grid.layer_spacing_m)");
  }
}

}  // namespace

double FleetDoneS(const SurveyPlan& s) {
  double done = 0.0;
  for (const VehiclePlan& v : s.vehicles) {
    done = std::max(done, v.flight.start_delay_s + v.flight_time_s);
  }
  return done;
}

void CheckSurveyGrid(const mission::Mission& mission, const GridOptions& options) {
  NegotiationResult everyone;
  for (const mission::Vehicle& v : mission.fleet) {
    VehicleShare s;
    s.id = v.id;
    s.participated = true;
    everyone.shares.push_back(s);
  }
  std::vector<int> members;
  GridInputs in = GridInputsOf(mission, everyone, options, &members);
  in.angle_rad = options.angle_deg.value_or(0.0) * std::numbers::pi / 180.0;
  CheckGridSize(in);
}

double LayerStepM(const GridOptions& options) {
  return std::max(options.layer_spacing_m, options.min_separation_m + options.VerticalMarginM());
}

/// Every vehicle's plan on `grid`, not yet kept apart (no take-off delays).
SurveyPlan PlanVehiclesOnGrid(const mission::Mission& mission, const GridOptions& options,
                              const CoverageOptions& coverage, const SurveyLimits& limits,
                              const std::vector<int>& members, Grid grid) {
  SurveyPlan out;
  out.grid = std::move(grid);
  CountCells(options, &out);
  const std::vector<double> altitude = FlownAltitudes(mission, members, options, &out.warnings);
  for (size_t m = 0; m < members.size(); ++m) {
    out.vehicles.push_back(PlanVehicle(mission, out.grid, static_cast<int>(m), members[m],
                                       altitude[members[m]], options, coverage, limits,
                                       &out.warnings));
  }
  PlannedQos(mission, &out);
  return out;
}

/// The grid angles to plan in full: the asked one or, for `angle_deg: auto`,
/// those the search keeps, each scored by its vehicles' plans before they
/// are kept apart (the separation is most of a plan's time: 0.9 of La
/// Mancha's), rad; the field's own angles first, `*field_angles` of them.
std::vector<double> AnglesToPlan(const mission::Mission& mission, const GridOptions& options,
                                 const CoverageOptions& coverage, const SurveyLimits& limits,
                                 const std::vector<int>& members, const GridInputs& in,
                                 size_t* field_angles) {
  if (options.angle_deg || options.mode != GridMode::kFootprint) {
    *field_angles = 1;
    return {options.angle_deg.value_or(0.0) * std::numbers::pi / 180.0};
  }
  // Scored with the decomposition alone: the wavefront's exact search on
  // small parts was nine tenths of Mendoza's scoring time.
  CoverageOptions quick = coverage;
  if (quick.planner == PlannerChoice::kAuto) quick.planner = PlannerChoice::kDecomposition;
  const AngleScorer score = [&](double angle_rad) {
    GridInputs at = in;
    at.angle_rad = angle_rad;
    AngleScore e{angle_rad, std::numeric_limits<double>::infinity(), 0.0};
    try {
      const SurveyPlan p =
          PlanVehiclesOnGrid(mission, options, quick, limits, members, BuildGrid(at));
      e.done_s = FleetDoneS(p);
      e.qos = p.qos;
    } catch (const Error&) {
    }
    return e;
  };
  const AngleSearch search = SearchGridAngles(CandidateGridAngles(mission.field, in.flyable),
                                              options.angle_step_deg, score);
  *field_angles = search.field_angles;
  return search.to_plan_rad;
}

SurveyPlan PlanReflight(const mission::Mission& mission, const SurveyPlan& flown,
                        const std::vector<int>& cells, const GridOptions& options,
                        const CoverageOptions& coverage, const SurveyLimits& limits) {
  std::vector<int> members;
  for (const VehiclePlan& v : flown.vehicles) {
    for (size_t i = 0; i < mission.fleet.size(); ++i) {
      if (mission.fleet[i].id == v.id) members.push_back(static_cast<int>(i));
    }
  }
  Grid grid = flown.grid;
  std::vector<char> wanted(grid.state.size(), 0);
  for (int c : cells) wanted[c] = 1;
  for (size_t c = 0; c < grid.state.size(); ++c) {
    if (!wanted[c] && grid.state[c] == CellState::kTarget) grid.state[c] = CellState::kOutside;
  }
  // Every vehicle is planned, those without a gap too: the altitude layers
  // are the fleet's, and a vehicle left out would move the ones above it.
  SurveyPlan all = PlanVehiclesOnGrid(mission, options, coverage, limits, members, std::move(grid));
  SurveyPlan out = all;
  out.vehicles.clear();
  out.warnings.clear();
  for (VehiclePlan& v : all.vehicles) {
    if (v.cells > 0) out.vehicles.push_back(std::move(v));
  }
  for (const std::string& w : all.warnings) {
    if (w.find("has no cell to photograph") == std::string::npos) out.warnings.push_back(w);
  }
  Separate(options, &out);
  return out;
}

SurveyPlan PlanSurvey(const mission::Mission& mission, const NegotiationResult& negotiation,
                      const GridOptions& options, const CoverageOptions& coverage,
                      const SurveyLimits& limits) {
  RequireValid(options, ErrorSource::kPlan);
  RequireValid(coverage, ErrorSource::kPlan);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<int> members;
  GridInputs in = GridInputsOf(mission, negotiation, options, &members);
  // Every angle kept is planned and the best plan kept (`angle_deg: auto`,
  // PickPlan): only the whole plans know the take-off delays. A grid whose
  // plan fails is passed over; when all fail, the error is the first one.
  std::vector<SurveyPlan> plans;
  std::vector<bool> searched;
  std::exception_ptr first_error;
  size_t field_angles = 0;
  const std::vector<double> angles =
      AnglesToPlan(mission, options, coverage, limits, members, in, &field_angles);
  for (size_t k = 0; k < angles.size(); ++k) {
    try {
      in.angle_rad = angles[k];
      SurveyPlan p = PlanVehiclesOnGrid(mission, options, coverage, limits, members, BuildGrid(in));
      Separate(options, &p);
      plans.push_back(std::move(p));
      searched.push_back(k >= field_angles);
    } catch (const Error&) {
      if (!first_error) first_error = std::current_exception();
    }
  }
  if (plans.empty()) std::rethrow_exception(first_error);
  DropSlowerSearchedPlans(searched, &plans);
  SurveyPlan best = std::move(plans[PickPlan(plans, coverage)]);
  best.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

SurveyPlan PlanSurvey(const mission::Mission& mission, const NegotiationResult& negotiation,
                      const GridOptions& grid, const CoverageOptions& coverage,
                      double reserve_fraction) {
  SurveyLimits limits;
  limits.reserve_fraction = reserve_fraction;
  return PlanSurvey(mission, negotiation, grid, coverage, limits);
}

}  // namespace fleetmap::planning
