#include "control_sim/flight.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "control_sim/battery.h"
#include "control_sim/controller.h"
#include "control_sim/trajectories.h"
#include "control_sim/vehicle_loop.h"
#include "control_sim/wind.h"
#include "core/error.h"
#include "pipeline/config/config.h"
#include "mission/plane_geometry.h"
#include "planning/survey/detour.h"
#include "planning/negotiation/negotiation.h"
#include "planning/survey/survey_plan.h"
#include "tests/test_util.h"

namespace fleetmap::control_sim {
namespace {

const mission::PlatformPhysics kHummingbird =
    mission::BuiltinPlatforms().at("hummingbird").physics;

/// Along-wind (u), cross-wind (v) and vertical (w) turbulence met by a
/// vehicle flying east at `airspeed` through the mean air of a 10 m/s wind
/// from the north, at 20 m, sampled every dt after the filters settle.
struct Uvw {
  std::vector<double> u, v, w;
};
Uvw DrydenSeries(unsigned seed, double airspeed, double dt, int steps) {
  WindOptions o;
  o.speed_mps = 10.0;
  DrydenWind wind(o, seed);
  const Eigen::Vector3d position(0, 0, 20.0);
  const Eigen::Vector3d velocity = wind.MeanWind(position) + Eigen::Vector3d(airspeed, 0, 0);
  Uvw s;
  for (int i = 0; i < steps; ++i) {
    wind.Step(position, velocity, dt);
    if (i < 10000) continue;  // let the filters reach their stationary state
    const Eigen::Vector3d t = wind.turbulence();
    s.u.push_back(-t.y());
    s.v.push_back(t.x());
    s.w.push_back(t.z());
  }
  return s;
}

double Sigma(const std::vector<double>& x) {
  double sum = 0, sq = 0;
  for (double v : x) sum += v, sq += v * v;
  const double n = static_cast<double>(x.size()), mean = sum / n;
  return std::sqrt(sq / n - mean * mean);
}

TEST(Wind, DrydenTurbulenceHasTheModelsSigma) {
  const DrydenScales s = DrydenAt(10.0, 20.0);
  const Uvw t = DrydenSeries(7, 12.0, 0.02, 1'500'000);  // 30 000 s, thousands of length scales
  EXPECT_NEAR(Sigma(t.u), s.sigma_u, 0.05 * s.sigma_u);
  EXPECT_NEAR(Sigma(t.v), s.sigma_v, 0.05 * s.sigma_v);
  EXPECT_NEAR(Sigma(t.w), s.sigma_w, 0.05 * s.sigma_w);
}

/// MIL-F-8785C Dryden autocorrelations, normalised: u (first order)
/// exp(-V tau / L); v and w (second order) (1 - V tau / 2L) exp(-V tau / L).
double DrydenCorrelation(bool first_order, double length_m, double airspeed_mps, double tau_s) {
  const double x = airspeed_mps * tau_s / length_m;
  return first_order ? std::exp(-x) : (1 - x / 2) * std::exp(-x);
}

/// The normalised autocorrelation of `x` at a lag of `lag` samples.
double Autocorrelation(const std::vector<double>& x, int lag) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double c0 = 0, c = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    c0 += (x[i] - mean) * (x[i] - mean);
    if (i + lag < x.size()) c += (x[i] - mean) * (x[i + lag] - mean);
  }
  return c / c0;
}

// The spectrum, not only the sigma (issue 18): each component's
// autocorrelation at lags of a quarter to two of its time scales L / V.
TEST(Wind, DrydenTurbulenceHasTheModelsAutocorrelation) {
  const double airspeed = 12.0, dt = 0.02;
  const DrydenScales s = DrydenAt(10.0, 20.0);
  const Uvw t = DrydenSeries(11, airspeed, dt, 1'500'000);
  for (double scales : {0.25, 0.5, 1.0, 2.0}) {
    const auto lag = [&](double length) {
      return static_cast<int>(std::lround(scales * length / airspeed / dt));
    };
    const double tu = lag(s.length_u) * dt, tw = lag(s.length_w) * dt;
    EXPECT_NEAR(Autocorrelation(t.u, lag(s.length_u)), DrydenCorrelation(true, s.length_u, airspeed, tu), 0.05)
        << "u at " << scales << " L/V";
    EXPECT_NEAR(Autocorrelation(t.v, lag(s.length_v)), DrydenCorrelation(false, s.length_v, airspeed, tu), 0.05)
        << "v at " << scales << " L/V";
    EXPECT_NEAR(Autocorrelation(t.w, lag(s.length_w)), DrydenCorrelation(false, s.length_w, airspeed, tw), 0.05)
        << "w at " << scales << " L/V";
  }
}

// The filters are fed the airspeed once (issue 18: the loop added the
// 20 ft wind to it, which halved the turbulence's time scale at a hover).
// A vehicle hovering at 20 m in a 5 m/s wind: the vertical gusts it meets
// decorrelate at its airspeed, fitted from their autocorrelation.
TEST(Flight, TheTurbulenceAtAHoverDecorrelatesAtTheAirspeed) {
  SimulationOptions o;
  o.sensors.ideal = true;
  o.wind.speed_mps = 5.0;
  o.wind.direction_deg = 270.0;
  VehicleLoop loop(kHummingbird, o, 5, Eigen::Vector3d(0, 0, 20), true);
  const ReferenceFn hold = HoldReference(Eigen::Vector3d(0, 0, 20));
  std::vector<double> w;
  double airspeed_sum = 0;
  const int per_sample = 20;  // 20 Hz
  for (int i = 0; i < 1800 * 400; ++i) {
    loop.Step(i * loop.dt(), hold);
    if (i % per_sample) continue;
    w.push_back(loop.wind().z());
    airspeed_sum += loop.AirspeedMps();
  }
  const double airspeed = airspeed_sum / static_cast<double>(w.size());
  const double length = DrydenAt(o.wind.speed_mps, 20.0).length_w;
  const double sample_s = per_sample * loop.dt();
  std::vector<double> measured;
  for (int lag = 1; lag <= 40; ++lag) measured.push_back(Autocorrelation(w, lag));
  double best_v = 0, best = 1e9;
  for (double v = 1.0; v <= 30.0; v += 0.05) {
    double e = 0;
    for (int lag = 1; lag <= 40; ++lag) {
      e += std::pow(measured[lag - 1] - DrydenCorrelation(false, length, v, lag * sample_s), 2);
    }
    if (e < best) best = e, best_v = v;
  }
  RecordProperty("fitted_airspeed_mps", std::to_string(best_v));
  RecordProperty("mean_airspeed_mps", std::to_string(airspeed));
  EXPECT_NEAR(best_v, airspeed, 0.15 * airspeed) << "the mean airspeed was " << airspeed << " m/s";
}

// The accelerometer reads the specific force in the body frame and the
// filter rotates it to ENU with the attitude it measured (issue 18: the
// noise was added to the true ENU acceleration, so an attitude error never
// leaked gravity into the horizontal). Level and still, with a 2 degree
// AHRS error and a perfect accelerometer: the horizontal reading is g x the
// attitude error; with an exact AHRS, a tilted vehicle reads its true
// acceleration.
TEST(Sensors, TheAccelerometerIsRotatedWithTheMeasuredAttitude) {
  SimulationOptions o;
  o.sensors.attitude_sigma_deg = 2.0;
  o.sensors.accel_sigma_mps2 = 0.0;
  SensorSuite sensors(o, 3);
  QuadState level;
  sensors.Initialise(level);
  double horizontal_sq = 0, vertical_sq = 0;
  int n = 0;
  for (int i = 1; i <= 4000; ++i) {
    sensors.Update(i / o.imu_rate_hz, level, Eigen::Vector3d::Zero());
    const Eigen::Vector3d a = sensors.raw().accel_enu_mps2;
    horizontal_sq += a.head<2>().squaredNorm() / 2;
    vertical_sq += a.z() * a.z();
    ++n;
  }
  const double tilt_mps2 = 9.81 * 2.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(std::sqrt(horizontal_sq / n), tilt_mps2, 0.1 * tilt_mps2);
  EXPECT_LT(std::sqrt(vertical_sq / n), 0.15 * tilt_mps2);  // second order: g (1 - cos)

  o.sensors.attitude_sigma_deg = 0.0;
  SensorSuite exact(o, 3);
  QuadState tilted;
  tilted.attitude = FromEuler(Eigen::Vector3d(0.3, -0.2, 1.0));
  exact.Initialise(tilted);
  const Eigen::Vector3d accel(1.5, -0.5, 0.2);
  exact.Update(1.0, tilted, accel);
  EXPECT_LT((exact.raw().accel_enu_mps2 - accel).norm(), 1e-9);
}

TEST(Wind, MilSpecScalesAtTwentyMetres) {
  const DrydenScales s = DrydenAt(10.0, 20.0);  // 65.6 ft
  EXPECT_NEAR(s.sigma_w, 1.0, 1e-9);            // 0.1 W20
  EXPECT_NEAR(s.sigma_u, 1.0 / std::pow(0.177 + 0.000823 * 65.617, 0.4), 1e-6);
  EXPECT_NEAR(s.length_w, 20.0, 1e-6);
  EXPECT_GT(MeanWindAt(10.0, 20.0), 10.0);  // log profile above 6 m
}

TEST(Flight, BacksteppingHoldsPositionInSteadyWind) {
  SimulationOptions o;
  o.controller = "backstepping_fst";
  o.sensors.ideal = true;
  o.wind.speed_mps = 10.0;
  o.wind.turbulence = false;
  const TrackingResult r =
      FlyReference(kHummingbird, o, HoldReference(Eigen::Vector3d(0, 0, 20)), 6.0, 5.0, 1);
  EXPECT_LT(r.max_error_m, 0.05);
}

TEST(Flight, BacksteppingFstBeatsPidOnTableA1) {
  // Seed Table A.1: 20 m, 10 m/s wind, reference speeds 2, 5, 10 m/s;
  // backstepping+FST at or below 1.2 / 3.8 / 6.7 % and below PID.
  SimulationOptions o;
  o.sensors.ideal = true;
  o.wind.speed_mps = 10.0;
  o.wind.direction_deg = 270.0;
  const double paper[] = {1.2, 3.8, 6.7};
  int k = 0;
  for (double v : {2.0, 5.0, 10.0}) {
    o.controller = "pid";
    const TrackingResult pid = FlyReference(kHummingbird, o, CircleReference(25, 20, v), 60, 20, 42);
    o.controller = "backstepping_fst";
    const TrackingResult bs = FlyReference(kHummingbird, o, CircleReference(25, 20, v), 60, 20, 42);
    const double bs_pct = 100 * bs.mean_error_m / 20.0;
    EXPECT_LT(bs.mean_error_m, pid.mean_error_m) << v << " m/s";
    EXPECT_LE(bs_pct, paper[k++]) << v << " m/s";
    EXPECT_NEAR(bs.mean_speed_mps, v, 0.1 * v);
  }
}

// Table A.1 like for like (issue 18): PID had no acceleration feed-forward
// and backstepping had it, so their difference mixed the two. The ablation
// adds one thing per row. On this vehicle the feed-forward is what takes
// PID's 10 m/s error down by more than 3 x; the backstepping law and the
// FST set-points, given the same feed-forward, change it by less than
// 15 %, and do not beat PID with feed-forward (an honest null result, as
// the report says).
TEST(Flight, TableA1sAblationSeparatesTheFeedForwardFromTheAttitudeLaw) {
  SimulationOptions o;
  o.sensors.ideal = true;
  o.wind.speed_mps = 10.0;
  o.wind.direction_deg = 270.0;
  std::map<std::string, double> pe;
  for (const std::string& c : ControllerNames()) {
    o.controller = c;
    const TrackingResult r = FlyReference(kHummingbird, o, CircleReference(25, 20, 10.0), 60, 20, 42);
    pe[c] = 100 * r.mean_error_m / 20.0;
  }
  EXPECT_GT(pe["pid"], 3.0 * pe["pid_ff"]) << "the feed-forward";
  EXPECT_NEAR(pe["backstepping"], pe["pid_ff"], 0.15 * pe["pid_ff"]) << "the attitude law";
  EXPECT_NEAR(pe["backstepping_fst"], pe["backstepping"], 0.15 * pe["backstepping"]) << "the FST";
  EXPECT_GE(pe["backstepping_fst"], pe["pid_ff"]) << "if it now wins, say so in the report";
}

struct Flown {
  pipeline::Config config;
  planning::SurveyPlan plan;
  FleetFlight fleet;
};

Flown FlyBelmonte(SimulationOptions* override_options = nullptr) {
  Flown f{pipeline::LoadConfig(testing_util::SourcePath("datasets/belmonte/mission.yaml")), {}, {}};
  if (override_options) f.config.simulation = *override_options;
  const auto neg = planning::Negotiate(f.config.mission, f.config.grid, f.config.negotiation);
  f.plan = planning::PlanSurvey(f.config.mission, neg, f.config.grid, f.config.coverage,
                                f.config.negotiation.reserve_fraction);
  std::vector<mission::FlightPlan> plans;
  for (const auto& v : f.plan.vehicles) plans.push_back(v.flight);
  f.fleet = FlyFleet(f.config.mission, plans, f.config.simulation,
                     f.config.negotiation.reserve_fraction);
  return f;
}

// The seed's 30 Hz attitude law (issue 38): with the torque held between
// its updates, backstepping left its altitude by 47.3 m, backstepping+FST
// by 7.5 m and pid_ff by 22.1 m. The rate damping now runs every physics
// step, as on the AscTec's low-level processor.
TEST(Flight, EveryControllerHoldsBelmontesAltitudesWithTheAttitudeLawAt30Hz) {
  SimulationOptions o =
      pipeline::LoadConfig(testing_util::SourcePath("datasets/belmonte/mission.yaml")).simulation;
  o.attitude_rate_hz = 30.0;
  for (const std::string& controller : ControllerNames()) {
    o.controller = controller;
    const Flown f = FlyBelmonte(&o);
    for (const FlightLog& log : f.fleet.vehicles) {
      EXPECT_LT(log.metrics.altitude_error_max_m, 1.5) << controller << " " << log.vehicle;
      EXPECT_EQ(log.metrics.photos, log.metrics.photos_planned) << controller << " " << log.vehicle;
    }
  }
}

TEST(Flight, BelmonteMissionTakesEveryPhotoAndLands) {
  const Flown f = FlyBelmonte();
  ASSERT_EQ(f.fleet.vehicles.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const FlightLog& log = f.fleet.vehicles[i];
    const VehicleMetrics& m = log.metrics;
    EXPECT_EQ(m.photos, f.plan.vehicles[i].cells) << log.vehicle;
    EXPECT_EQ(static_cast<int>(log.captures.size()), m.photos);
    EXPECT_FALSE(m.returned_home);
    EXPECT_GT(m.effective_time_s, 0);
    EXPECT_GT(m.hover_time_s, 0);
    // The seed's Table VIII: TC = TE + T̄E (141 + 42 = 183), TM = TL + TC;
    // TL the setup and the time on the ground before the take-off. Before,
    // TC ran from take-off to touchdown and TM added the start delay to TL.
    EXPECT_DOUBLE_EQ(m.coverage_time_s, m.effective_time_s + m.hover_time_s);
    EXPECT_GT(m.airborne_time_s, m.coverage_time_s + 10.0);  // the climb and the descent
    EXPECT_NEAR(m.grounded_time_s, m.setup_time_s + f.plan.vehicles[i].flight.start_delay_s, 0.01);
    EXPECT_DOUBLE_EQ(m.mission_time_s, m.grounded_time_s + m.coverage_time_s);
    EXPECT_NEAR(m.elapsed_time_s, m.grounded_time_s + m.airborne_time_s, 0.01);
    // HE as Table VII: 20.67 m flown for 20 m is 3.35 %.
    EXPECT_NEAR(m.altitude_error_pct,
                100.0 * std::abs(m.mean_altitude_m - f.plan.vehicles[i].flight.waypoints.front().altitude_m) /
                    f.plan.vehicles[i].flight.waypoints.front().altitude_m, 1e-9);
    EXPECT_LE(m.altitude_error_pct, m.height_error_abs_mean_pct);
    EXPECT_GT(m.battery_used_pct, 1.0);
    // The plan leaves the reserve in the pack.
    EXPECT_LT(m.battery_used_pct, 100.0 * (1.0 - f.config.negotiation.reserve_fraction));
    EXPECT_EQ(m.sorties, 1);
    EXPECT_FALSE(m.forced_landing);
    EXPECT_TRUE(log.errors.empty());
    // GPS-limited tracking (1.5 m sigma) and barometric altitude.
    EXPECT_LT(m.position_error_rmse_m, 4.0);
    EXPECT_LT(m.altitude_error_pct, 5.0);
    EXPECT_LT(log.rows.back().position.z(), 0.1);  // on the ground at the end
    // Geotags are measured, not the truth, but close to it.
    for (const CaptureEvent& c : log.captures) {
      const double err = (c.measured_utm - c.true_utm).norm();
      EXPECT_GT(err, 0.0);
      EXPECT_LT(err, 10.0);
    }
  }
  EXPECT_GT(f.fleet.min_separation_m, f.config.grid.min_separation_m);
}

// A 10 m square no-fly zone around vehicle 0's fifth photo waypoint.
mission::NoFlyZone ZoneOnThePath(const planning::SurveyPlan& plan) {
  int photos = 0;
  for (const mission::Waypoint& w : plan.vehicles[0].flight.waypoints) {
    if (w.action != mission::WaypointAction::kPhoto || ++photos < 5) continue;
    const mission::Utm c = w.utm;
    return {"shed", {c + mission::Utm(-5, -5), c + mission::Utm(5, -5), c + mission::Utm(5, 5),
                     c + mission::Utm(-5, 5)}};
  }
  ADD_FAILURE() << "vehicle 0 has fewer than 5 photos";
  return {};
}

TEST(Flight, AFlightIntoANoFlyZoneIsAWarning) {
  // The zone is added after planning, so the flight goes straight through.
  Flown f = FlyBelmonte();
  f.config.mission.field.no_fly.push_back(ZoneOnThePath(f.plan));
  std::vector<mission::FlightPlan> plans;
  for (const auto& v : f.plan.vehicles) plans.push_back(v.flight);
  const FleetFlight fleet = FlyFleet(f.config.mission, plans, f.config.simulation,
                                     f.config.negotiation.reserve_fraction);
  EXPECT_EQ(fleet.no_fly_clearance_m, 0.0);
  bool warned = false;
  for (const std::string& w : fleet.warnings) {
    warned = warned || w.find(f.plan.vehicles[0].id + " flew into the no-fly zone 'shed'") == 0;
  }
  EXPECT_TRUE(warned);
}

TEST(Flight, APlanMadeWithTheZoneStaysClearOfItUnderWind) {
  Flown first = FlyBelmonte();
  pipeline::Config c = first.config;
  c.mission.field.no_fly.push_back(ZoneOnThePath(first.plan));
  const auto neg = planning::Negotiate(c.mission, c.grid, c.negotiation);
  const auto plan = planning::PlanSurvey(c.mission, neg, c.grid, c.coverage,
                                         c.negotiation.reserve_fraction);
  std::vector<mission::FlightPlan> plans;
  for (const auto& v : plan.vehicles) plans.push_back(v.flight);
  const FleetFlight fleet = FlyFleet(c.mission, plans, c.simulation, c.negotiation.reserve_fraction);
  EXPECT_GT(fleet.no_fly_clearance_m, 1.0) << fleet.no_fly_clearance_where;
  for (const std::string& w : fleet.warnings) EXPECT_EQ(w.find("flew into"), std::string::npos) << w;
}

// With attitude_hz 2 (the old default) the sensor noise drove the attitude
// into 30-degree oscillations on the Mendoza fleet's long legs and hovers,
// and the mixer's added thrust made one vehicle climb 49 m above its 40 m.
TEST(Flight, EveryVehicleHoldsItsAltitudeOnTheMendozaFleet) {
  pipeline::Config c =
      pipeline::LoadConfig(testing_util::SourcePath("datasets/mendoza_pivots/mission.yaml"));
  const auto neg = planning::Negotiate(c.mission, c.grid, c.negotiation);
  const auto plan = planning::PlanSurvey(c.mission, neg, c.grid, c.coverage,
                                         c.negotiation.reserve_fraction);
  std::vector<mission::FlightPlan> plans;
  for (const auto& v : plan.vehicles) plans.push_back(v.flight);
  for (const char* controller : {"pid", "backstepping_fst"}) {
    c.simulation.controller = controller;
    const FleetFlight fleet = FlyFleet(c.mission, plans, c.simulation,
                                       c.negotiation.reserve_fraction);
    for (const FlightLog& log : fleet.vehicles) {
      double worst_m = 0.0, tilt_deg = 0.0;
      for (const LogRow& r : log.rows) {
        if (r.phase != "leg" && r.phase != "hover") continue;
        worst_m = std::max(worst_m, std::abs(r.position.z() - r.reference.z()));
        tilt_deg = std::max({tilt_deg, std::abs(r.rpy.x()) * 180 / std::numbers::pi,
                             std::abs(r.rpy.y()) * 180 / std::numbers::pi});
      }
      EXPECT_LT(worst_m, 1.5) << controller << " " << log.vehicle;
      EXPECT_NEAR(log.metrics.altitude_error_max_m, worst_m, 0.3) << controller << " " << log.vehicle;
      // No wind: nothing needs the 35-degree tilt limit.
      EXPECT_LT(tilt_deg, 34.0) << controller << " " << log.vehicle;
    }
  }
}

TEST(Flight, AVehicleFarOffItsAltitudeIsAWarning) {
  // A sluggish position loop in a strong slope stream (vertical wind): the
  // three vehicles end 9 to 20 m off their altitude.
  SimulationOptions o =
      pipeline::LoadConfig(testing_util::SourcePath("datasets/belmonte/mission.yaml")).simulation;
  o.gains.position_hz = 0.05;
  o.wind.slope_stream_mps = 10.0;
  const Flown f = FlyBelmonte(&o);
  bool warned = false;
  for (const FlightLog& log : f.fleet.vehicles) {
    if (log.metrics.altitude_error_max_m <= 3.0) continue;
    for (const std::string& w : log.warnings) {
      warned = warned || w.find(log.vehicle + " left its planned altitude by ") == 0;
    }
  }
  EXPECT_TRUE(warned);
}

TEST(Flight, IsDeterministicForASeed) {
  const Flown a = FlyBelmonte(), b = FlyBelmonte();
  for (size_t i = 0; i < a.fleet.vehicles.size(); ++i) {
    EXPECT_EQ(a.fleet.vehicles[i].metrics.position_error_rmse_m,
              b.fleet.vehicles[i].metrics.position_error_rmse_m);
    EXPECT_EQ(a.fleet.vehicles[i].rows.size(), b.fleet.vehicles[i].rows.size());
  }
}

TEST(Flight, ReturnsHomeAtTheReserve) {
  pipeline::Config c = pipeline::LoadConfig(testing_util::SourcePath("datasets/belmonte/mission.yaml"));
  const auto neg = planning::Negotiate(c.mission, c.grid, c.negotiation);
  const auto plan = planning::PlanSurvey(c.mission, neg, c.grid, c.coverage, 0.2);
  mission::Vehicle v = c.mission.fleet[1];
  v.platform.physics.battery_wh = 10.0;  // the plan needs about 11.5 Wh
  const FlightLog log = FlyPlan(plan.vehicles[1].flight, v, c.simulation, 0.2, 5);
  EXPECT_TRUE(log.metrics.returned_home);
  EXPECT_LT(log.metrics.photos, log.metrics.photos_planned);
  ASSERT_FALSE(log.warnings.empty());
  EXPECT_NE(log.warnings.back().find("returning home"), std::string::npos);
  EXPECT_LT(log.rows.back().position.z(), 0.1);
  // Landed where it should.
  const mission::Utm landing = log.origin + log.rows.back().position.head<2>();
  EXPECT_LT((landing - v.landing.utm).norm(), 3.0);
}

/// av2 of Belmonte on a pack that reaches the 20 % reserve part-way.
struct ShortPack {
  pipeline::Config config;
  planning::SurveyPlan plan;
  mission::Vehicle vehicle;
};
ShortPack ShortPackOnBelmonte(double battery_wh) {
  ShortPack p{pipeline::LoadConfig(testing_util::SourcePath("datasets/belmonte/mission.yaml")), {}, {}};
  const auto neg = planning::Negotiate(p.config.mission, p.config.grid, p.config.negotiation);
  p.plan = planning::PlanSurvey(p.config.mission, neg, p.config.grid, p.config.coverage, 0.2);
  p.vehicle = p.config.mission.fleet[1];
  p.vehicle.platform.physics.battery_wh = battery_wh;
  return p;
}

/// Time of the first row after `t_s`.
size_t RowAt(const FlightLog& log, double t_s) {
  size_t k = 0;
  while (k + 1 < log.rows.size() && log.rows[k].t_s < t_s) ++k;
  return k;
}

/// Closest horizontal approach to `ring` from row `from` on, airborne.
double ClearanceFrom(const FlightLog& log, size_t from, const mission::Ring& ring) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = from; k < log.rows.size(); ++k) {
    if (log.rows[k].position.z() < 0.5) continue;
    best = std::min(best, mission::PointRingDistanceM(log.origin + log.rows[k].position.head<2>(), ring));
  }
  return best;
}

/// The time the vehicle turned for home (its first "returning" row).
double ReturnTime(const FlightLog& log, const mission::FlightPlan& plan) {
  // The reference leaves the plan: the first leg row heading to the landing
  // site after the warning; the warning names the time.
  for (const std::string& w : log.warnings) {
    const size_t at = w.find("at t = ");
    if (at != std::string::npos && (w.find("returning home") != std::string::npos)) {
      return std::stod(w.substr(at + 7));
    }
  }
  ADD_FAILURE() << "no return in " << plan.vehicle_id << "'s flight";
  return 0.0;
}

// The return at the reserve used to fly straight home, across whatever lay
// between (issue 16: "flew into the no-fly zone" on the way home).
TEST(Flight, AReturnAtTheReserveGoesRoundAZoneOnTheWayHome) {
  ShortPack p = ShortPackOnBelmonte(10.0);  // the plan needs about 11.5 Wh
  const mission::FlightPlan& plan = p.plan.vehicles[1].flight;
  const FlightLog straight = FlyPlan(plan, p.vehicle, p.config.simulation, 0.2, 5);
  const double t_return = ReturnTime(straight, plan);
  // A 16 m zone half-way along the straight way home.
  const size_t k = RowAt(straight, t_return);
  const mission::Utm from = straight.origin + straight.rows[k].position.head<2>();
  const mission::Utm mid = from + 0.5 * (p.vehicle.landing.utm - from);
  const mission::Ring zone{mid + mission::Utm(-8, -8), mid + mission::Utm(8, -8),
                           mid + mission::Utm(8, 8), mid + mission::Utm(-8, 8)};
  ASSERT_GT((mid - from).norm(), 30.0);
  EXPECT_EQ(ClearanceFrom(straight, k, zone), 0.0);  // what the old return did

  const double margin_m = 10.0;
  const RouteFn route = planning::DetourRoute({{"shed", zone}}, margin_m);
  const FlightLog round = FlyPlan(plan, p.vehicle, p.config.simulation, 0.2, 5, route);
  EXPECT_TRUE(round.metrics.returned_home);
  EXPECT_NEAR(ReturnTime(round, plan), t_return, 1e-6);  // the same flight until then
  EXPECT_GE(ClearanceFrom(round, RowAt(round, t_return), zone), margin_m / 2);
  EXPECT_LT(round.rows.back().position.z(), 0.1);
  const mission::Utm landed = round.origin + round.rows.back().position.head<2>();
  EXPECT_LT((landed - p.vehicle.landing.utm).norm(), 3.0);
  EXPECT_TRUE(round.errors.empty());
}

// The charge stopped at 0 % and the vehicle flew on (La Mancha, 13 m/s:
// 60-86 s airborne at 0 %, 31.8 Wh from a 30 Wh pack); then it came down
// under power from 0 %, ending at 104 % of its pack.
TEST(Flight, ACriticalBatteryIsAForcedLandingWhereTheVehicleIsWithinItsPack) {
  ShortPack p = ShortPackOnBelmonte(5.0);
  const mission::FlightPlan& plan = p.plan.vehicles[1].flight;
  // No reserve, and a way home round a zone 400 m longer than the straight
  // line the return's budget assumes: the critical level comes on the way.
  const RouteFn detour = [](const mission::Utm& from, const mission::Utm&) {
    return std::vector<mission::Utm>{from + mission::Utm(200, 0)};
  };
  const FlightLog log = FlyPlan(plan, p.vehicle, p.config.simulation, 0.0, 5, detour);
  EXPECT_TRUE(log.metrics.returned_home);
  EXPECT_TRUE(log.metrics.critical_battery);
  EXPECT_TRUE(log.metrics.forced_landing);
  ASSERT_EQ(log.errors.size(), 1u);
  EXPECT_NE(log.errors[0].find(p.vehicle.id + ": battery at its critical level (5 %"),
            std::string::npos) << log.errors[0];
  EXPECT_NE(log.errors[0].find("forced landing where it was"), std::string::npos);
  EXPECT_LT(log.metrics.photos, log.metrics.photos_planned);
  EXPECT_LT(log.rows.back().position.z(), 0.1);
  const mission::Utm landed = log.origin + log.rows.back().position.head<2>();
  EXPECT_GT((landed - p.vehicle.landing.utm).norm(), 20.0);
  // Down within the pack, at or above the critical level: the descent's
  // energy was kept for it.
  EXPECT_LE(log.metrics.energy_wh, 5.0 * 0.96);
  EXPECT_LE(log.metrics.battery_used_pct, 96.0);
  for (const LogRow& r : log.rows) ASSERT_GE(r.battery_pct, 4.0) << "at t = " << r.t_s;
  // It came down where it was when the level was reached.
  size_t critical = 0;
  while (critical < log.rows.size() && log.rows[critical].phase != "land") ++critical;
  ASSERT_LT(critical, log.rows.size());
  const mission::Utm at_critical = log.origin + log.rows[critical].position.head<2>();
  EXPECT_LT((landed - at_critical).norm(), 5.0);
}

TEST(Flight, AnAbortSendsTheVehicleHomeAroundAZone) {
  ShortPack p = ShortPackOnBelmonte(23.3);
  const mission::FlightPlan& plan = p.plan.vehicles[1].flight;
  SimulationOptions o = p.config.simulation;
  o.abort_at_s[p.vehicle.id] = 150.0;
  const FlightLog straight = FlyPlan(plan, p.vehicle, o, 0.2, 5);
  EXPECT_TRUE(straight.metrics.aborted);
  EXPECT_FALSE(straight.metrics.returned_home);
  EXPECT_LT(straight.metrics.photos, straight.metrics.photos_planned);
  const size_t k = RowAt(straight, 150.0);
  const mission::Utm from = straight.origin + straight.rows[k].position.head<2>();
  const mission::Utm mid = from + 0.5 * (p.vehicle.landing.utm - from);
  const mission::Ring zone{mid + mission::Utm(-6, -6), mid + mission::Utm(6, -6),
                           mid + mission::Utm(6, 6), mid + mission::Utm(-6, 6)};
  ASSERT_GT((mid - from).norm(), 20.0);
  EXPECT_EQ(ClearanceFrom(straight, k, zone), 0.0);
  const FlightLog round =
      FlyPlan(plan, p.vehicle, o, 0.2, 5, planning::DetourRoute({{"shed", zone}}, 10.0));
  EXPECT_TRUE(round.metrics.aborted);
  EXPECT_EQ(round.metrics.photos, straight.metrics.photos);
  EXPECT_GE(ClearanceFrom(round, k, zone), 5.0);
  const mission::Utm landed = round.origin + round.rows.back().position.head<2>();
  EXPECT_LT((landed - p.vehicle.landing.utm).norm(), 3.0);
  EXPECT_EQ(round.metrics.sorties, 1);  // an abort does not resume
}

// A reserve return with a spare pack: swap on the ground, then on from
// where it stopped, until every photo is taken.
TEST(Flight, AfterAReserveReturnASparePackResumesWhereItStopped) {
  ShortPack p = ShortPackOnBelmonte(10.0);
  p.vehicle.batteries = 4;
  SimulationOptions o = p.config.simulation;
  o.battery_swap_s = 90.0;
  const FlightLog log = FlyPlan(p.plan.vehicles[1].flight, p.vehicle, o, 0.2, 5);
  EXPECT_TRUE(log.metrics.returned_home);
  EXPECT_EQ(log.metrics.photos, log.metrics.photos_planned);
  EXPECT_GE(log.metrics.sorties, 2);
  EXPECT_LE(log.metrics.sorties, 4);
  EXPECT_TRUE(log.errors.empty());
  // Every pack's energy, not the last one's (issue 38: 22.95 Wh of 54.4).
  ASSERT_EQ(log.metrics.sortie_energy_wh.size(), static_cast<size_t>(log.metrics.sorties));
  double sum_wh = 0.0;
  for (double wh : log.metrics.sortie_energy_wh) sum_wh += wh;
  EXPECT_DOUBLE_EQ(log.metrics.energy_wh, sum_wh);
  EXPECT_GT(log.metrics.energy_wh, 10.0);  // more than one pack holds
  EXPECT_LE(log.metrics.battery_used_pct, 100.0);
  // Each photo once, in the plan's order.
  for (size_t i = 1; i < log.captures.size(); ++i) {
    EXPECT_GT(log.captures[i].waypoint, log.captures[i - 1].waypoint);
  }
  // Swaps on the ground for battery_swap_s each; no pack below 0.
  double swap_s = 0.0;
  int last_sortie = 1;
  for (size_t k = 1; k < log.rows.size(); ++k) {
    if (log.rows[k].phase == "swap") {
      swap_s += log.rows[k].t_s - log.rows[k - 1].t_s;
      EXPECT_LT(log.rows[k].position.z(), 0.1);
    }
    EXPECT_GE(log.rows[k].sortie, last_sortie);
    last_sortie = log.rows[k].sortie;
    EXPECT_GT(log.rows[k].battery_pct, 0.0);
  }
  EXPECT_NEAR(swap_s, 90.0 * (log.metrics.sorties - 1), 0.5 * log.metrics.sorties);
  EXPECT_EQ(last_sortie, log.metrics.sorties);
  // Each later sortie climbs to the survey altitude at the site before it
  // leaves: its legs are flown at the plan's altitude.
  const double altitude = p.plan.vehicles[1].altitude_m;
  int legs_later = 0;
  for (const LogRow& r : log.rows) {
    if (r.sortie < 2 || r.phase != "leg") continue;
    ++legs_later;
    EXPECT_NEAR(r.position.z(), altitude, 3.0) << "t = " << r.t_s << " s, sortie " << r.sortie;
    if (std::abs(r.position.z() - altitude) > 3.0) break;
  }
  EXPECT_GT(legs_later, 0);
}

// Flights closer than min_separation_m used to pass without a word.
TEST(Flight, AnApproachCloserThanTheSeparationIsAWarningNamingBothAndWhen) {
  Flown f = FlyBelmonte();
  // av2 flies av1's plan, 10 s behind it.
  std::vector<mission::FlightPlan> plans = {f.plan.vehicles[0].flight, f.plan.vehicles[0].flight};
  plans[1].vehicle_id = f.plan.vehicles[1].id;
  plans[1].start_delay_s += 10.0;
  const FleetFlight fleet = FlyFleet(f.config.mission, plans, f.config.simulation,
                                     f.config.negotiation.reserve_fraction, {}, 10.0);
  EXPECT_LT(fleet.min_separation_m, 10.0);
  ASSERT_FALSE(fleet.separation_breaches.empty());
  const std::string& b = fleet.separation_breaches.front();
  EXPECT_EQ(b.find("av1 and av2 came within "), 0u) << b;
  EXPECT_NE(b.find(" m of each other at t = "), std::string::npos) << b;
  EXPECT_NE(b.find("closer than grid.min_separation_m = 10.0 m"), std::string::npos) << b;
  bool warned = false;
  for (const std::string& w : fleet.warnings) warned = warned || w == b;
  EXPECT_TRUE(warned);
  // Without a separation to keep, nothing is said.
  EXPECT_TRUE(FlyFleet(f.config.mission, plans, f.config.simulation,
                       f.config.negotiation.reserve_fraction).separation_breaches.empty());
}

TEST(Flight, UnstableGainsAreReportedNotTurnedIntoNan) {
  SimulationOptions o;
  o.sensors.ideal = true;
  o.gains.attitude_hz = 80.0;  // beyond what 400 Hz physics and motor lag allow
  try {
    FlyReference(kHummingbird, o, CircleReference(25, 20, 5), 30, 0, 1);
    FAIL() << "expected divergence";
  } catch (const fleetmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
    EXPECT_EQ(e.exit_code(), 4);
  }
}

TEST(Flight, WindBeyondTheWindLoadIsAWarning) {
  SimulationOptions o;
  o.wind.speed_mps = 9.0;  // Table V: 8 m/s
  o.wind.turbulence = false;
  Flown f = FlyBelmonte(&o);
  bool warned = false;
  for (const std::string& w : f.fleet.warnings) warned = warned || w.find("wind load") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Battery, HoverEnduranceIsTableVs) {
  // 0.7 efficiency on the whole 23.3 Wh gave 28.3 min: calibrated since.
  const double p = PowerW(kHummingbird, kHummingbird.mass_kg * 9.81, 0.0, 0.0);
  const double minutes = kHummingbird.battery_wh / p * 60.0;
  EXPECT_NEAR(minutes, 25.0, 0.05);  // Table V: 25 min
  EXPECT_NEAR(HoverEnduranceMin(kHummingbird), 25.0, 0.05);
  mission::PlatformPhysics p70 = kHummingbird;
  p70.power_efficiency = 0.7;
  EXPECT_NEAR(HoverEnduranceMin(p70), 28.3, 0.1);
  EXPECT_NEAR(EfficiencyForHoverMin(kHummingbird, 25.0), kHummingbird.power_efficiency, 1e-3);
  // A pack that cannot hover that long at any efficiency.
  EXPECT_EQ(EfficiencyForHoverMin(kHummingbird, 90.0), 0.0);
  // Forward flight at moderate speed needs less induced power.
  EXPECT_LT(PowerW(kHummingbird, kHummingbird.mass_kg * 9.81, 8.0, 0.0), p);
  const auto ar = mission::BuiltinPlatforms().at("ar100").physics;
  EXPECT_NEAR(ar.battery_wh / PowerW(ar, ar.mass_kg * 9.81, 0, 0) * 60.0, 20.0, 0.05);
}

}  // namespace
}  // namespace fleetmap::control_sim
