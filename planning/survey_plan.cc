#include "planning/survey_plan.h"

#include <algorithm>
#include <numeric>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "mission/error.h"
#include "mission/plane_geometry.h"
#include "mission/text_format.h"
#include "planning/detour.h"
#include "planning/slab_geometry.h"

namespace fleetmap::planning {
namespace {

using mission::Utm;
using mission::Waypoint;
using mission::WaypointAction;

constexpr double kVerticalSpeedMps = 2.0;

/// Maximal runs of same-owner target cells along rows: a boustrophedon needs
/// about two turns per run, so fewer runs means fewer turns.
long RowRuns(const Grid& g) {
  long runs = 0;
  for (int r = 0; r < g.rows; ++r) {
    int prev = -2;
    for (int c = 0; c < g.cols; ++c) {
      const int i = g.Index(r, c);
      const int owner = g.state[i] == CellState::kTarget ? g.owner[i] : -2;
      if (owner != -2 && owner != prev) ++runs;
      prev = owner;
    }
  }
  return runs;
}

std::vector<double> CandidateAngles(const mission::Field& field,
                                    const std::vector<mission::Polygon>& flyable) {
  std::vector<double> angles{0.0, LongAxisAngle(flyable)};
  const double perimeter = field.PerimeterM();
  for (size_t i = 0; i < field.boundary.size(); ++i) {
    const Utm e = field.boundary[(i + 1) % field.boundary.size()] - field.boundary[i];
    if (e.norm() > 0.1 * perimeter) angles.push_back(std::atan2(e.y(), e.x()));
  }
  // Fold into [0, pi/2): a grid looks the same every quarter turn.
  for (double& a : angles) {
    a = std::fmod(a, std::numbers::pi / 2);
    if (a < 0) a += std::numbers::pi / 2;
  }
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-3; }),
               angles.end());
  return angles;
}

Waypoint MakeWaypoint(const mission::GeoFrame& frame, const Utm& p, double alt,
                      WaypointAction action, double hold) {
  Waypoint w;
  w.utm = p;
  w.position = frame.ToLatLon(p);
  w.altitude_m = alt;
  w.action = action;
  w.hold_s = hold;
  return w;
}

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

/// Closest approach of two planned flights; parked vehicles (on the ground)
/// do not count.
double PairSeparation(const mission::FlightPlan& a, const mission::FlightPlan& b,
                      double* at_s) {
  double best = std::numeric_limits<double>::infinity();
  const double end = std::min(PlannedDurationS(a) + a.start_delay_s,
                              PlannedDurationS(b) + b.start_delay_s);
  for (double t = 0; t <= end; t += 0.5) {
    const Eigen::Vector3d pa = PlannedPosition(a, t), pb = PlannedPosition(b, t);
    if (pa.z() < 0.5 || pb.z() < 0.5) continue;
    const double d = (pa - pb).norm();
    if (d < best) {
      best = d;
      *at_s = t;
    }
  }
  return best;
}

/// Delays take-offs, in fleet order and in steps of 5 s, until every pair of
/// flights keeps `min_m` apart (vehicles sharing a site take off in turn).
/// Returns the closest approach that remains.
double Deconflict(std::vector<VehiclePlan>& plans, double min_m, std::string* where) {
  constexpr double kStepS = 5.0, kMaxDelayS = 1800.0;
  for (size_t i = 1; i < plans.size(); ++i) {
    for (double delay = 0.0; delay <= kMaxDelayS; delay += kStepS) {
      plans[i].flight.start_delay_s = delay;
      bool clear = true;
      for (size_t j = 0; j < i && clear; ++j) {
        double t = 0;
        clear = PairSeparation(plans[i].flight, plans[j].flight, &t) >= min_m;
      }
      if (clear) break;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < plans.size(); ++i) {
    for (size_t j = i + 1; j < plans.size(); ++j) {
      double t = 0;
      const double d = PairSeparation(plans[i].flight, plans[j].flight, &t);
      if (d < best) {
        best = d;
        *where = plans[i].id + " and " + plans[j].id + " at t = " + Fixed(t, 1) + " s";
      }
    }
  }
  return best;
}

}  // namespace

std::vector<double> WaypointTimesS(const mission::FlightPlan& plan) {
  std::vector<double> times;
  const auto& w = plan.waypoints;
  if (w.empty()) return times;
  double t = plan.start_delay_s + w[0].altitude_m / kVerticalSpeedMps;
  times.push_back(t);
  for (size_t i = 1; i < w.size(); ++i) {
    t += w[i - 1].hold_s + (w[i].utm - w[i - 1].utm).norm() / plan.speed_mps +
         std::abs(w[i].altitude_m - w[i - 1].altitude_m) / kVerticalSpeedMps;
    times.push_back(t);
  }
  return times;
}

double PlannedDurationS(const mission::FlightPlan& plan) {
  const std::vector<double> t = WaypointTimesS(plan);
  return t.empty() ? 0.0 : t.back() + plan.waypoints.back().hold_s - plan.start_delay_s;
}

Eigen::Vector3d PlannedPosition(const mission::FlightPlan& plan, double t_s) {
  const auto& w = plan.waypoints;
  if (w.empty()) return Eigen::Vector3d::Zero();
  // The vehicle waits on the ground below the first waypoint.
  Eigen::Vector3d prev(w[0].utm.x(), w[0].utm.y(), 0.0);
  double t = plan.start_delay_s;
  if (t_s <= t) return prev;
  for (size_t i = 0; i < w.size(); ++i) {
    const Eigen::Vector3d next(w[i].utm.x(), w[i].utm.y(), w[i].altitude_m);
    const double leg = (next.head<2>() - prev.head<2>()).norm() / plan.speed_mps +
                       std::abs(next.z() - prev.z()) / kVerticalSpeedMps;
    if (t_s <= t + leg) {
      const double f = leg > 0 ? (t_s - t) / leg : 1.0;
      return prev + f * (next - prev);
    }
    t += leg;
    if (t_s <= t + w[i].hold_s) return next;
    t += w[i].hold_s;
    prev = next;
  }
  return prev;
}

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

SurveyPlan PlanSurvey(const mission::Mission& mission,
                      const NegotiationResult& negotiation,
                      const GridOptions& options, const CoverageOptions& coverage,
                      double reserve_fraction) {
  const auto t0 = std::chrono::steady_clock::now();
  SurveyPlan out;
  const std::vector<mission::Polygon> flyable = mission.field.Flyable();

  // Participants, in fleet order; their footprints set the cell size.
  std::vector<int> members;
  GridInputs in;
  in.flyable = flyable;
  const std::vector<Obstacle> obstacles = ObstaclesOf(mission.field);
  for (const auto& z : mission.field.no_fly) in.no_fly.push_back(z.ring);
  in.strips = options.separation == Separation::kStrips;
  in.max_cells = options.max_cells;
  in.cell_w_m = in.cell_h_m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < negotiation.shares.size(); ++i) {
    if (!negotiation.shares[i].participated) continue;
    members.push_back(static_cast<int>(i));
    in.shares.push_back(negotiation.shares[i].area);
    const mission::Footprint f = mission.fleet[i].FootprintM();
    in.cell_w_m = std::min(in.cell_w_m, f.width_m * (1.0 - options.side_overlap));
    in.cell_h_m = std::min(in.cell_h_m, f.height_m * (1.0 - options.front_overlap));
  }
  if (options.mode == GridMode::kFixed) {
    in.fixed_rows = options.rows;
    in.fixed_cols = options.cols;
  }
  if (options.optimise_angle && options.mode == GridMode::kFootprint) {
    long best_runs = std::numeric_limits<long>::max();
    for (double a : CandidateAngles(mission.field, flyable)) {
      in.angle_rad = a;
      const Grid g = BuildGrid(in);
      const long runs = RowRuns(g);
      if (runs < best_runs) {
        best_runs = runs;
        out.grid = g;
      }
    }
  } else {
    in.angle_rad = options.optimise_angle && options.mode == GridMode::kFixed
                       ? 0.0
                       : options.angle_deg * std::numbers::pi / 180.0;
    out.grid = BuildGrid(in);
  }
  const Grid& g = out.grid;
  out.security_cells = g.Count(CellState::kSecurity);
  // Photo centres on the two sides of a one-cell strip are two cells apart:
  // their footprints, a cell / (1 - overlap) long, overlap only when the
  // overlap is above one half.
  const double least_overlap = std::min(options.front_overlap, options.side_overlap);
  if (out.security_cells > 0 && options.mode == GridMode::kFootprint && least_overlap <= 0.5) {
    out.warnings.push_back(
        "photos on the two sides of a security strip may not overlap (front_overlap " +
        Fixed(options.front_overlap, 2) + ", side_overlap " + Fixed(options.side_overlap, 2) +
        "; across a one-cell strip they overlap only above 0.5), so the map may not tie "
        "the vehicles' blocks together and then places them by GPS alone; "
        "grid.separation: altitude flies no strips");
  }
  out.no_fly_cells = g.Count(CellState::kNoFly);
  out.target_cells = g.Count(CellState::kTarget) + out.security_cells;

  // Altitude layers.
  std::vector<double> altitude(mission.fleet.size());
  for (size_t i = 0; i < mission.fleet.size(); ++i) altitude[i] = mission.fleet[i].altitude_m;
  if (options.separation == Separation::kAltitude) {
    const double step = std::max(options.layer_spacing_m, options.min_separation_m);
    std::vector<double> asked;
    for (int vi : members) asked.push_back(altitude[vi]);
    std::vector<int> order;
    const std::vector<double> layer = LayerAltitudesM(asked, step, &order);
    for (int k : order) {
      const int vi = members[k];
      if (layer[k] == asked[k]) continue;
      out.warnings.push_back(mission.fleet[vi].id + " flies at " + Fixed(layer[k], 1) +
                             " m instead of " + Fixed(asked[k], 1) +
                             " m to keep its own altitude layer " + Fixed(step, 1) +
                             " m from the next");
      altitude[vi] = layer[k];
    }
    const int top = order.empty() ? -1 : members[order.back()];
    const double top_m = top < 0 ? 0.0 : altitude[top];
    if (top_m > mission::kMaxAltitudeM) {
      throw Error("planning", "altitude layers " + Fixed(step, 1) + " m apart put " +
                                  mission.fleet[top].id + " at " + Fixed(top_m, 1) +
                                  " m, above the " + Fixed(mission::kMaxAltitudeM, 0) +
                                  " m that fleetmap plans for; fly fewer vehicles, a smaller "
                                  "grid.layer_spacing_m, or grid.separation: strips");
    }
  }

  for (size_t m = 0; m < members.size(); ++m) {
    const auto tv = std::chrono::steady_clock::now();
    const int vi = members[m];
    const mission::Vehicle& v = mission.fleet[vi];
    VehiclePlan plan;
    plan.id = v.id;
    plan.altitude_m = altitude[vi];
    plan.endurance_s = v.EnduranceS(reserve_fraction);
    std::vector<std::vector<int>> parts = FloodFill(g, [&](int i) {
      return g.state[i] == CellState::kTarget && g.owner[i] == static_cast<int>(m);
    });
    if (parts.empty()) {
      out.warnings.push_back(v.id + " has no cell to photograph in its share");
    }
    if (parts.size() > 1) {
      std::string list;
      for (size_t p = 0; p < parts.size(); ++p) {
        list += (p ? "; " : "") + CellList(g, parts[p]);
      }
      out.warnings.push_back(v.id + ": its sub-area is in " + std::to_string(parts.size()) +
                             " parts that cannot be reached from each other (" + list +
                             "); they are joined by transit flights");
    }
    // Visit the parts nearest first, from the take-off site.
    Utm pos = v.takeoff.utm;
    mission::FlightPlan& f = plan.flight;
    f.vehicle_id = v.id;
    f.speed_mps = v.speed_mps;
    // Cells are footprint width along u and height along v: face along v.
    f.yaw_rad = out.grid.angle_rad + std::numbers::pi / 2;
    f.waypoints.push_back(MakeWaypoint(mission.frame, v.takeoff.utm, plan.altitude_m,
                                       WaypointAction::kTakeoff, 0.0));
    // Every leg keeps clear of the no-fly zones: where the straight line
    // does not, plain waypoints at the survey altitude lead around them.
    std::string from = "its take-off site '" + v.takeoff.name + "'";
    auto fly_to = [&](const Utm& p, double alt, WaypointAction action, double hold,
                      const std::string& to) {
      std::string blocking;
      const auto via = Detour(f.waypoints.back().utm, p, obstacles, options.no_fly_margin_m,
                              &blocking);
      if (!via) {
        for (const Obstacle& o : obstacles) {
          for (const auto& [end, name] : {std::pair{f.waypoints.back().utm, from}, std::pair{p, to}}) {
            if (mission::InsideRing(end, o.ring)) {
              throw Error("planning", v.id + ": " + name + " is inside the no-fly zone '" +
                                          o.name + "'");
            }
          }
        }
        throw Error("planning", v.id + ": no way from " + from + " to " + to +
                                    " keeps clear of the no-fly zone '" + blocking +
                                    "' (grid.no_fly_margin_m = " +
                                    Fixed(options.no_fly_margin_m, 1) + " m)");
      }
      for (const Utm& c : *via) {
        f.waypoints.push_back(
            MakeWaypoint(mission.frame, c, plan.altitude_m, WaypointAction::kFly, 0.0));
        ++plan.detour_waypoints;
      }
      f.waypoints.push_back(MakeWaypoint(mission.frame, p, alt, action, hold));
      from = to;
    };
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
      std::vector<char> shot(g.state.size(), 0);
      for (int c : path.cells) {
        const bool first = !shot[c];
        shot[c] = 1;
        fly_to(g.Center(c), plan.altitude_m, first ? WaypointAction::kPhoto : WaypointAction::kFly,
               first ? coverage.photo_hold_s : 0.0, "cell " + g.CellName(c));
      }
      pos = g.Center(path.cells.back());
      plan.cells += static_cast<int>(parts[next].size());
      plan.turns += path.turns;
      plan.revisits += path.revisits;
      plan.reasons.push_back(why);
      plan.parts.push_back(std::move(path));
    }
    fly_to(v.landing.utm, 0.0, WaypointAction::kLand, 0.0,
           "its landing site '" + v.landing.name + "'");
    plan.search_complete = !plan.parts.empty();
    for (const CellPath& p : plan.parts) plan.search_complete = plan.search_complete && p.search_complete;
    std::string planners;
    for (const CellPath& p : plan.parts) {
      if (planners.find(p.planner) == std::string::npos) {
        planners += (planners.empty() ? "" : "+") + p.planner;
      }
    }
    plan.planner = planners.empty() ? "none" : planners;
    plan.path_length_m = f.LengthM();
    plan.flight_time_s = PlannedDurationS(f) + plan.turns * coverage.turn_time_s;
    if (plan.flight_time_s > plan.endurance_s) {
      out.warnings.push_back(v.id + ": the plan takes " + Fixed(plan.flight_time_s / 60, 1) +
                             " min, more than the " + Fixed(plan.endurance_s / 60, 1) +
                             " min it can fly keeping its reserve; it will return home early");
    }
    plan.planning_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count();
    out.sampled_cells += plan.cells;
    out.total_turns += plan.turns;
    out.vehicles.push_back(std::move(plan));
  }
  out.qos = out.target_cells > 0 ? static_cast<double>(out.sampled_cells) / out.target_cells : 0.0;
  if (out.target_cells > 0 && out.sampled_cells == 0) {
    throw Error("planning",
                "the plans photograph none of the field's " + std::to_string(out.target_cells) +
                    " target cells (QoS 0 %): " + std::to_string(out.security_cells) +
                    " of them are security strips between " +
                    std::to_string(mission.fleet.size()) +
                    " vehicles' shares; fly fewer vehicles, or grid.separation: altitude");
  }
  std::string where;
  out.min_separation_m = out.vehicles.size() > 1
                             ? Deconflict(out.vehicles, options.min_separation_m, &where)
                             : 0.0;
  for (const VehiclePlan& v : out.vehicles) {
    if (v.flight.start_delay_s > 0) {
      out.warnings.push_back(v.id + " takes off " + Fixed(v.flight.start_delay_s, 0) +
                             " s after the fleet's start to keep clear of the others");
    }
  }
  // Plans that pass with a warning would be flown: what cannot be flown
  // safely, or photographs nothing, is an error.
  if (out.vehicles.size() > 1 && out.min_separation_m < options.min_separation_m) {
    throw Error("planning", "planned flights come within " + Fixed(out.min_separation_m, 1) +
                                " m of each other (" + where +
                                "), closer than grid.min_separation_m = " +
                                Fixed(options.min_separation_m, 1) +
                                " m; fly fewer vehicles, or separate them (grid.separation: "
                                "strips or altitude, grid.layer_spacing_m)");
  }
  out.planning_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace fleetmap::planning
