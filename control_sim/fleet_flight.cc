#include <cmath>
#include <limits>

#include "control_sim/flight.h"
#include "control_sim/vehicle_loop.h"
#include "core/error.h"
#include "mission/plane_geometry.h"
#include "core/text_format.h"

namespace fleetmap::control_sim {
namespace {

/// Closest approach of two airborne vehicles on the logs' common clock; a
/// breach each time a pair comes closer than `min_m` (0: not checked).
void MeasureSeparation(double min_m, FleetFlight* fleet) {
  fleet->min_separation_m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < fleet->vehicles.size(); ++i) {
    for (size_t j = i + 1; j < fleet->vehicles.size(); ++j) {
      const FlightLog &a = fleet->vehicles[i], &b = fleet->vehicles[j];
      const size_t n = std::min(a.rows.size(), b.rows.size());
      bool inside = false;
      double closest = 0, closest_t = 0;
      for (size_t k = 0; k <= n; ++k) {
        double d = std::numeric_limits<double>::infinity();
        if (k < n && a.rows[k].position.z() >= 0.5 && b.rows[k].position.z() >= 0.5) {
          const LogRow &ra = a.rows[k], &rb = b.rows[k];
          const Eigen::Vector2d pa = a.origin + ra.position.head<2>();
          const Eigen::Vector2d pb = b.origin + rb.position.head<2>();
          d = std::hypot((pa - pb).norm(), ra.position.z() - rb.position.z());
          if (d < fleet->min_separation_m) {
            fleet->min_separation_m = d;
            fleet->min_separation_where =
                a.vehicle + " and " + b.vehicle + " at t = " + Fixed(ra.t_s, 1) + " s";
          }
        }
        const bool below = d < min_m;
        if (below && (!inside || d < closest)) {
          closest = d;
          closest_t = a.rows[k].t_s;
        }
        if (inside && !below) {
          fleet->separation_breaches.push_back(
              a.vehicle + " and " + b.vehicle + " came within " + Fixed(closest, 1) +
              " m of each other at t = " + Fixed(closest_t, 1) +
              " s, closer than grid.min_separation_m = " + Fixed(min_m, 1) + " m");
        }
        inside = below;
      }
    }
  }
  for (const std::string& b : fleet->separation_breaches) fleet->warnings.push_back(b);
}

/// Closest horizontal approach of an airborne vehicle to a no-fly zone, and
/// a warning for each vehicle that flew into one.
void MeasureNoFlyClearance(const mission::Mission& mission, FleetFlight* fleet) {
  fleet->no_fly_clearance_m = std::numeric_limits<double>::infinity();
  for (const FlightLog& f : fleet->vehicles) {
    for (const mission::NoFlyZone& z : mission.field.no_fly) {
      bool entered = false;
      for (const LogRow& r : f.rows) {
        if (r.position.z() < 0.5) continue;
        const double d = mission::PointRingDistanceM(f.origin + r.position.head<2>(), z.ring);
        if (d < fleet->no_fly_clearance_m) {
          fleet->no_fly_clearance_m = d;
          fleet->no_fly_clearance_where =
              f.vehicle + " from '" + z.name + "' at t = " + Fixed(r.t_s, 1) + " s";
        }
        if (d == 0.0 && !entered) {
          entered = true;
          fleet->warnings.push_back(f.vehicle + " flew into the no-fly zone '" + z.name +
                                    "' at t = " + Fixed(r.t_s, 1) + " s");
        }
      }
    }
  }
}

}  // namespace

FleetFlight FlyFleet(const mission::Mission& mission, const std::vector<mission::FlightPlan>& plans,
                     const SimulationOptions& options, double reserve_fraction,
                     const RouteFn& route, double min_separation_m) {
  RequireValid(options, ErrorSource::kSimulate);
  FleetFlight fleet;
  for (size_t i = 0; i < plans.size(); ++i) {
    const mission::Vehicle* v = mission.FindVehicle(plans[i].vehicle_id);
    if (!v) throw Error(ErrorSource::kSimulate, "no vehicle '" + plans[i].vehicle_id + "' in the mission");
    const unsigned seed = static_cast<unsigned>(mission.seed * 1000003u + i * 7u + 1u);
    fleet.vehicles.push_back(FlyPlan(plans[i], *v, options, reserve_fraction, seed, route));
    for (const std::string& w : fleet.vehicles.back().warnings) fleet.warnings.push_back(w);
    for (const std::string& e : fleet.vehicles.back().errors) fleet.errors.push_back(e);
  }
  // Rows are on a common clock at log_rate_hz from t = 0.
  MeasureSeparation(min_separation_m, &fleet);
  MeasureNoFlyClearance(mission, &fleet);
  return fleet;
}

TrackingResult FlyReference(const mission::PlatformPhysics& physics,
                            const SimulationOptions& o, const ReferenceFn& ref,
                            double duration_s, double settle_s, unsigned seed) {
  const Reference r0 = ref(0.0);
  VehicleLoop loop(physics, o, seed, r0.position, /*airborne=*/true);
  TrackingResult out;
  double err = 0, err2 = 0, speed = 0, alt = 0, alt_err = 0;
  long n = 0;
  for (double t = 0.0; t < duration_s; t += loop.dt()) {
    loop.Step(t, ref);
    const Reference r = ref(t);
    const std::string why = loop.Diverged(r.position);
    if (!why.empty()) {
      throw Error(ErrorSource::kSimulate, "the " + o.controller + " controller diverged at t = " +
                                     Fixed(t, 2) + " s (" + why + ")", ExitCode::kStageFailed);
    }
    if (t < settle_s) continue;
    const QuadState& q = loop.state();
    const double e = (q.position.head<2>() - r.position.head<2>()).norm();
    err += e;
    err2 += e * e;
    out.max_error_m = std::max(out.max_error_m, e);
    speed += q.velocity.head<2>().norm();
    alt += q.position.z();
    alt_err += std::abs(q.position.z() - r.position.z());
    ++n;
  }
  if (n > 0) {
    out.mean_error_m = err / n;
    out.rmse_m = std::sqrt(err2 / n);
    out.mean_speed_mps = speed / n;
    out.mean_altitude_m = alt / n;
    out.altitude_error_pct = 100.0 * (alt_err / n) / std::max(1.0, r0.position.z());
  }
  out.final_position = loop.state().position;
  return out;
}

}  // namespace fleetmap::control_sim
