#include "control_sim/flight.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "control_sim/battery.h"
#include "control_sim/quadrotor.h"
#include "control_sim/sensors.h"
#include "control_sim/wind.h"
#include "mission/plane_geometry.h"
#include "mission/error.h"
#include "mission/text_format.h"

namespace fleetmap::control_sim {
namespace {

using Eigen::Vector3d;

constexpr double kVerticalSpeedMps = 2.0;
constexpr double kLandingSpeedMps = 1.0;
constexpr double kSettleTimeoutS = 20.0;
/// A simulated vehicle this far off its planned altitude is warned about.
constexpr double kAltitudeWarningM = 3.0;

/// A straight segment from a to b on a trapezoidal speed profile, starting
/// at t0; a hold keeps b.
struct Segment {
  Vector3d a, b;
  double t0 = 0.0;
  double vmax = 1.0, amax = 1.0;
  double yaw = 0.0;

  double Duration() const {
    const double d = (b - a).norm();
    if (d < 1e-9) return 0.0;
    const double ta = vmax / amax;
    if (amax * ta * ta >= d) return 2.0 * std::sqrt(d / amax);
    return 2 * ta + (d - amax * ta * ta) / vmax;
  }
  Reference At(double t) const {
    Reference r;
    r.yaw = yaw;
    const double d = (b - a).norm();
    if (d < 1e-9) {
      r.position = b;
      return r;
    }
    const Vector3d u = (b - a) / d;
    const double T = Duration();
    const double tau = std::clamp(t - t0, 0.0, T);
    double ta = vmax / amax, v_peak = vmax;
    if (amax * ta * ta >= d) {
      ta = T / 2;
      v_peak = amax * ta;
    }
    double s, v, acc;
    if (tau < ta) {
      s = 0.5 * amax * tau * tau;
      v = amax * tau;
      acc = amax;
    } else if (tau < T - ta) {
      s = 0.5 * amax * ta * ta + v_peak * (tau - ta);
      v = v_peak;
      acc = 0;
    } else {
      const double rem = T - tau;
      s = d - 0.5 * amax * rem * rem;
      v = amax * rem;
      acc = -amax;
    }
    if (t - t0 <= 0 || t - t0 >= T) acc = 0;
    r.position = a + s * u;
    r.velocity = v * u;
    r.acceleration = acc * u;
    return r;
  }
};

enum class Phase { kGround, kTakeoff, kLeg, kHover, kLand, kDone };

const char* PhaseName(Phase p) {
  switch (p) {
    case Phase::kGround: return "ground";
    case Phase::kTakeoff: return "takeoff";
    case Phase::kLeg: return "leg";
    case Phase::kHover: return "hover";
    case Phase::kLand: return "land";
    case Phase::kDone: return "done";
  }
  return "?";
}

/// One vehicle in the loop: model, wind, sensors, controller, battery.
class VehicleLoop {
 public:
  VehicleLoop(const mission::PlatformPhysics& physics, const SimulationOptions& o,
              unsigned seed, const Vector3d& start, bool airborne = false, double yaw = 0.0)
      : o_(o),
        quad_(physics),
        wind_(MakeWind(o.wind, seed * 7919u + 1)),
        sensors_(o, seed * 104729u + 3),
        controller_(MakeController(o.controller, physics, o.gains)),
        battery_(physics.battery_wh),
        dt_(1.0 / o.physics_rate_hz),
        control_period_(1.0 / o.control_rate_hz) {
    state_.position = start;
    state_.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()));
    state_.rotor_speed.setConstant(airborne ? quad_.HoverRotorSpeed() : 0.0);
    sensors_.Initialise(state_);
  }

  /// Advances one physics step following `ref`.
  void Step(double t, const ReferenceFn& ref) {
    const double airspeed = (state_.velocity - wind_now_).norm();
    wind_now_ = wind_->Step(state_.position, airspeed + o_.wind.speed_mps, dt_);
    const Vector3d accel = quad_.Acceleration(state_, wind_now_);
    sensors_.Update(t, state_, accel);
    if (t + 1e-12 >= next_control_) {
      next_control_ = t + control_period_;
      controller_->Outer(t, sensors_.estimate(), ref, control_period_);
    }
    const Command c = controller_->Inner(sensors_.estimate(), dt_);
    const Eigen::Vector4d w = quad_.Mix(c.thrust_n, c.torque);
    quad_.Step(&state_, w, wind_now_, dt_);
    double thrust = 0;
    Vector3d torque;
    quad_.Forces(state_.rotor_speed, &thrust, &torque);
    power_w_ = PowerW(quad_.physics(), thrust, (state_.velocity - wind_now_).norm(),
                      state_.velocity.z());
    battery_.Drain(power_w_, dt_);
  }

  /// Sitting on the ground, motors off.
  void Idle(double t) {
    state_.velocity.setZero();
    state_.rates.setZero();
    state_.rotor_speed.setZero();
    wind_now_ = wind_->Step(state_.position, o_.wind.speed_mps, dt_);
    sensors_.Initialise(state_);
    controller_->Reset();
    next_control_ = t;
    power_w_ = 0.0;
  }

  /// NaN, a tilt beyond 80 degrees or a runaway: the loop has diverged.
  std::string Diverged(const Vector3d& reference) const {
    if (!state_.position.allFinite() || !state_.velocity.allFinite() ||
        !state_.attitude.coeffs().allFinite()) {
      return "the state is not a number";
    }
    const Vector3d rpy = EulerOf(state_.attitude);
    const double tilt = std::acos(std::clamp((state_.attitude * Vector3d::UnitZ()).z(), -1.0, 1.0));
    if (tilt > 80.0 * std::numbers::pi / 180.0) {
      return "tilt " + Fixed(tilt * 180 / std::numbers::pi, 0) + " deg (roll " +
             Fixed(rpy.x() * 180 / std::numbers::pi, 0) + ", pitch " +
             Fixed(rpy.y() * 180 / std::numbers::pi, 0) + ")";
    }
    const double err = (state_.position - reference).norm();
    if (err > 100.0) return "tracking error " + Fixed(err, 0) + " m";
    return "";
  }

  const QuadState& state() const { return state_; }
  const Estimate& estimate() const { return sensors_.estimate(); }
  const RawReadings& raw() const { return sensors_.raw(); }
  const Vector3d& wind() const { return wind_now_; }
  double power_w() const { return power_w_; }
  const Battery& battery() const { return battery_; }
  double dt() const { return dt_; }
  const std::string controller_name() const { return controller_->name(); }

 private:
  SimulationOptions o_;
  Quadrotor quad_;
  std::unique_ptr<WindModel> wind_;
  SensorSuite sensors_;
  std::unique_ptr<Controller> controller_;
  Battery battery_;
  QuadState state_;
  Vector3d wind_now_ = Vector3d::Zero();
  double dt_, control_period_, next_control_ = 0.0, power_w_ = 0.0;
};

}  // namespace

FlightLog FlyPlan(const mission::FlightPlan& plan, const mission::Vehicle& vehicle,
                  const SimulationOptions& o, double reserve_fraction, unsigned seed) {
  FlightLog log;
  log.vehicle = vehicle.id;
  log.controller = o.controller;
  if (plan.waypoints.size() < 2) {
    throw Error("control_sim", "vehicle " + vehicle.id + ": the flight plan has no waypoints");
  }
  log.origin = plan.waypoints.front().utm;
  auto local = [&](const mission::Waypoint& w) {
    return Vector3d(w.utm.x() - log.origin.x(), w.utm.y() - log.origin.y(), w.altitude_m);
  };
  if (o.wind.speed_mps + o.wind.gust_mps > vehicle.platform.wind_load_mps) {
    log.warnings.push_back(vehicle.id + ": wind of " + Fixed(o.wind.speed_mps, 1) + " m/s" +
                           (o.wind.gust_mps > 0 ? " with gusts of " + Fixed(o.wind.gust_mps, 1) + " m/s" : "") +
                           " exceeds the " + vehicle.platform.name + "'s wind load of " +
                           Fixed(vehicle.platform.wind_load_mps, 1) + " m/s");
  }
  const double max_speed = vehicle.platform.max_speed_mps;
  // On the ground facing the survey heading, so the camera's footprint
  // lies across the flight lines as the plan assumes.
  VehicleLoop loop(vehicle.platform.physics, o, seed, Vector3d(0, 0, 0), false, plan.yaw_rad);
  const double dt = loop.dt();
  const double altitude = plan.waypoints.front().altitude_m;

  Phase phase = Phase::kGround;
  Segment seg;
  seg.a = seg.b = Vector3d::Zero();
  seg.yaw = plan.yaw_rad;
  size_t next_wp = 0;  // waypoint the current segment goes to
  double hover_since = -1.0, settled_since = -1.0, airborne_since = -1.0;
  bool returning = false;
  VehicleMetrics& m = log.metrics;
  m.photos_planned = plan.PhotoCount();
  m.setup_time_s = o.setup_time_s;
  double err_sum = 0, err_sq = 0, alt_err_sum = 0, alt_err_sq = 0, alt_sum = 0;
  long err_n = 0;
  double speed_sum = 0, wind_sum = 0;
  long speed_n = 0, wind_n = 0;
  Vector3d last_pos = Vector3d::Zero();
  double next_log = 0.0;
  const double log_period = 1.0 / o.log_rate_hz;
  ReferenceFn ref = [&seg](double t) { return seg.At(t); };

  auto start_leg = [&](const Vector3d& from, const Vector3d& to, double t, double speed) {
    seg.a = from;
    seg.b = to;
    seg.t0 = t;
    seg.vmax = std::min(speed, max_speed);
    seg.amax = o.max_accel_mps2;
  };
  auto advance = [&](double t) {
    // Next waypoint after `next_wp`.
    ++next_wp;
    if (next_wp >= plan.waypoints.size()) {
      phase = Phase::kDone;
      return;
    }
    const mission::Waypoint& w = plan.waypoints[next_wp];
    Vector3d target = local(w);
    if (w.action == mission::WaypointAction::kLand) {
      target.z() = seg.b.z();  // fly there at altitude, then descend
    }
    start_leg(seg.b, target, t, plan.speed_mps);
    phase = Phase::kLeg;
  };

  const double t_end = o.max_time_s + plan.start_delay_s;
  double t = 0.0;
  for (; t < t_end && phase != Phase::kDone; t += dt) {
    switch (phase) {
      case Phase::kGround:
        loop.Idle(t);
        if (t >= plan.start_delay_s) {
          phase = Phase::kTakeoff;
          seg.a = Vector3d::Zero();
          seg.b = Vector3d(0, 0, altitude);
          seg.t0 = t;
          seg.vmax = kVerticalSpeedMps;
          seg.amax = 1.0;
          airborne_since = t;
        }
        break;
      case Phase::kTakeoff:
        loop.Step(t, ref);
        if (t - seg.t0 >= seg.Duration() && std::abs(loop.estimate().position.z() - altitude) < 1.0) {
          next_wp = 0;
          advance(t);
        }
        break;
      case Phase::kLeg: {
        loop.Step(t, ref);
        speed_sum += loop.state().velocity.head<2>().norm();
        ++speed_n;
        m.effective_time_s += dt;
        if (t - seg.t0 >= seg.Duration()) {
          const mission::Waypoint& w = plan.waypoints[next_wp];
          if (w.action == mission::WaypointAction::kLand) {
            phase = Phase::kLand;
            seg.a = seg.b;
            seg.b = Vector3d(seg.a.x(), seg.a.y(), 0.0);
            seg.t0 = t;
            seg.vmax = kLandingSpeedMps;
            seg.amax = 1.0;
          } else if (w.action == mission::WaypointAction::kPhoto && !returning) {
            phase = Phase::kHover;
            hover_since = t;
            settled_since = -1.0;
          } else {
            advance(t);
          }
        }
        break;
      }
      case Phase::kHover: {
        loop.Step(t, ref);
        m.hover_time_s += dt;
        const mission::Waypoint& w = plan.waypoints[next_wp];
        const Estimate& est = loop.estimate();
        const bool settled = (est.position - seg.b).norm() < o.waypoint_radius_m &&
                             est.velocity.norm() < o.settle_speed_mps;
        if (settled && settled_since < 0) settled_since = t;
        if (!settled && settled_since >= 0 && t - settled_since < w.hold_s) settled_since = -1;
        const bool timed_out = t - hover_since > kSettleTimeoutS;
        if ((settled_since >= 0 && t - settled_since >= w.hold_s) || timed_out) {
          if (timed_out) {
            log.warnings.push_back(vehicle.id + ": photo " + std::to_string(m.photos) +
                                   " taken without settling within " +
                                   Fixed(kSettleTimeoutS, 0) + " s at t = " + Fixed(t, 1) + " s");
          }
          CaptureEvent c;
          c.vehicle = vehicle.id;
          c.index = m.photos++;
          c.waypoint = static_cast<int>(next_wp);
          c.t_s = t;
          const QuadState& s = loop.state();
          c.true_utm = log.origin + s.position.head<2>();
          c.true_altitude_m = s.position.z();
          c.true_rpy = EulerOf(s.attitude);
          c.true_velocity = s.velocity;
          const RawReadings& raw = loop.raw();
          c.measured_utm = log.origin + raw.gps_position.head<2>();
          // Altitude from the barometer (GPS altitude is three times worse).
          c.measured_altitude_m = raw.baro_altitude_m;
          c.measured_rpy = raw.ahrs_rpy;
          log.captures.push_back(c);
          advance(t);
        }
        break;
      }
      case Phase::kLand:
        loop.Step(t, ref);
        if (loop.state().position.z() < 0.05 && t - seg.t0 >= seg.Duration()) {
          phase = Phase::kDone;
        }
        break;
      case Phase::kDone:
        break;
    }
    if (phase == Phase::kDone) break;
    const QuadState& s = loop.state();
    const Reference r = ref(t);
    if (phase != Phase::kGround) {
      const std::string why = loop.Diverged(r.position);
      if (!why.empty()) {
        throw Error("control_sim", "vehicle " + vehicle.id + ": the " + o.controller +
                                       " controller diverged at t = " + Fixed(t, 2) + " s during " +
                                       PhaseName(phase) + " to waypoint " + std::to_string(next_wp) +
                                       " (" + why + "); check simulation.gains", 4);
      }
      m.path_length_m += (s.position - last_pos).norm();
      wind_sum += loop.wind().norm();
      m.wind_max_mps = std::max(m.wind_max_mps, loop.wind().norm());
      ++wind_n;
      if (phase == Phase::kLeg || phase == Phase::kHover) {
        const double e = (s.position.head<2>() - r.position.head<2>()).norm();
        const double he = std::abs(s.position.z() - r.position.z());
        err_sum += e;
        err_sq += e * e;
        m.position_error_max_m = std::max(m.position_error_max_m, e);
        alt_err_sum += he;
        alt_err_sq += he * he;
        if (he > m.altitude_error_max_m) {
          m.altitude_error_max_m = he;
          m.altitude_error_max_at_s = t;
        }
        alt_sum += s.position.z();
        ++err_n;
      }
      // Return home at the reserve (seed §5.1).
      if (!returning && loop.battery().Remaining() < reserve_fraction &&
          (phase == Phase::kLeg || phase == Phase::kHover)) {
        returning = true;
        m.returned_home = true;
        log.warnings.push_back(vehicle.id + ": battery at the " + Fixed(reserve_fraction * 100, 0) +
                               " % reserve at t = " + Fixed(t, 0) + " s after " +
                               std::to_string(m.photos) + " of " + std::to_string(m.photos_planned) +
                               " photos; returning home");
        next_wp = plan.waypoints.size() - 1;
        Vector3d target = local(plan.waypoints.back());
        target.z() = s.position.z();
        start_leg(s.position, target, t, plan.speed_mps);
        phase = Phase::kLeg;
      }
    }
    last_pos = s.position;
    if (t + 1e-9 >= next_log) {
      next_log += log_period;
      const double e = (s.position.head<2>() - r.position.head<2>()).norm();
      log.rows.push_back({t, PhaseName(phase), s.position, r.position, e,
                          s.velocity.norm(), EulerOf(s.attitude), loop.wind(),
                          100.0 * loop.battery().Remaining(), loop.power_w()});
    }
  }
  if (phase != Phase::kDone) {
    log.warnings.push_back(vehicle.id + ": simulation stopped at simulation.max_time_s = " +
                           Fixed(o.max_time_s, 0) + " s before the flight ended");
  }
  // The last row on the ground.
  const QuadState& s = loop.state();
  log.rows.push_back({t, "done", s.position, s.position, 0.0, 0.0, EulerOf(s.attitude),
                      loop.wind(), 100.0 * loop.battery().Remaining(), 0.0});
  if (err_n > 0) {
    m.position_error_mean_m = err_sum / err_n;
    m.position_error_rmse_m = std::sqrt(err_sq / err_n);
    m.mean_altitude_m = alt_sum / err_n;
    m.altitude_error_rmse_m = std::sqrt(alt_err_sq / err_n);
    m.altitude_error_pct = 100.0 * (alt_err_sum / err_n) / altitude;
    m.position_error_pct = 100.0 * m.position_error_mean_m / altitude;
  }
  // Even a controller that does not diverge can leave its altitude (an
  // attitude oscillation makes the mixer add thrust): say so.
  if (m.altitude_error_max_m > kAltitudeWarningM) {
    log.warnings.push_back(vehicle.id + " left its planned altitude by " +
                           Fixed(m.altitude_error_max_m, 1) + " m at t = " +
                           Fixed(m.altitude_error_max_at_s, 1) +
                           " s; the controller is near its limits (simulation.gains)");
  }
  m.mean_speed_mps = speed_n ? speed_sum / speed_n : 0.0;
  m.wind_mean_mps = wind_n ? wind_sum / wind_n : 0.0;
  m.coverage_time_s = airborne_since >= 0 ? t - airborne_since : 0.0;
  m.mission_time_s = m.setup_time_s + plan.start_delay_s + m.coverage_time_s;
  m.energy_wh = loop.battery().UsedWh();
  m.battery_used_pct = 100.0 * (1.0 - loop.battery().Remaining());
  return log;
}

FleetFlight FlyFleet(const mission::Mission& mission, const std::vector<mission::FlightPlan>& plans,
                     const SimulationOptions& options, double reserve_fraction) {
  FleetFlight fleet;
  for (size_t i = 0; i < plans.size(); ++i) {
    const mission::Vehicle* v = mission.FindVehicle(plans[i].vehicle_id);
    if (!v) throw Error("control_sim", "no vehicle '" + plans[i].vehicle_id + "' in the mission");
    const unsigned seed = static_cast<unsigned>(mission.seed * 1000003u + i * 7u + 1u);
    fleet.vehicles.push_back(FlyPlan(plans[i], *v, options, reserve_fraction, seed));
    for (const std::string& w : fleet.vehicles.back().warnings) fleet.warnings.push_back(w);
  }
  // Rows are on a common clock at log_rate_hz from t = 0.
  fleet.min_separation_m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < fleet.vehicles.size(); ++i) {
    for (size_t j = i + 1; j < fleet.vehicles.size(); ++j) {
      const FlightLog &a = fleet.vehicles[i], &b = fleet.vehicles[j];
      const size_t n = std::min(a.rows.size(), b.rows.size());
      for (size_t k = 0; k < n; ++k) {
        const LogRow &ra = a.rows[k], &rb = b.rows[k];
        if (ra.position.z() < 0.5 || rb.position.z() < 0.5) continue;
        const Eigen::Vector2d pa = (a.origin + ra.position.head<2>());
        const Eigen::Vector2d pb = (b.origin + rb.position.head<2>());
        const double d = std::hypot((pa - pb).norm(), ra.position.z() - rb.position.z());
        if (d < fleet.min_separation_m) {
          fleet.min_separation_m = d;
          fleet.min_separation_where = a.vehicle + " and " + b.vehicle + " at t = " +
                                       Fixed(ra.t_s, 1) + " s";
        }
      }
    }
  }
  if (!std::isfinite(fleet.min_separation_m)) fleet.min_separation_m = 0.0;
  fleet.no_fly_clearance_m = std::numeric_limits<double>::infinity();
  for (const FlightLog& f : fleet.vehicles) {
    for (const mission::NoFlyZone& z : mission.field.no_fly) {
      bool entered = false;
      for (const LogRow& r : f.rows) {
        if (r.position.z() < 0.5) continue;
        const double d = mission::PointRingDistanceM(f.origin + r.position.head<2>(), z.ring);
        if (d < fleet.no_fly_clearance_m) {
          fleet.no_fly_clearance_m = d;
          fleet.no_fly_clearance_where = f.vehicle + " from '" + z.name + "' at t = " +
                                         Fixed(r.t_s, 1) + " s";
        }
        if (d == 0.0 && !entered) {
          entered = true;
          fleet.warnings.push_back(f.vehicle + " flew into the no-fly zone '" + z.name +
                                   "' at t = " + Fixed(r.t_s, 1) + " s");
        }
      }
    }
  }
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
      throw Error("control_sim", "the " + o.controller + " controller diverged at t = " +
                                     Fixed(t, 2) + " s (" + why + ")", 4);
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
