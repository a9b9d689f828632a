#include "control_sim/flight.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "control_sim/vehicle_loop.h"
#include "core/constants.h"
#include "core/error.h"
#include "core/text_format.h"

namespace fleetmap::control_sim {
namespace {

using Eigen::Vector3d;
using mission::WaypointAction;

constexpr double kSettleTimeoutS = 20.0;
/// A simulated vehicle this far off its planned altitude is warned about.
constexpr double kAltitudeWarningM = 3.0;
/// The way home and the descent from the critical level are budgeted at
/// the sortie's mean power so far (wind and control effort in it; at least
/// the hover power), times this, the descent for the time to come down at
/// the descent speed plus kDescentSettleS.
constexpr double kBudgetPowerMargin = 1.15;
constexpr double kDescentSettleS = 5.0;
/// Before this long in the air the sortie's mean is the climb's.
constexpr double kMeanPowerAfterS = 30.0;

enum class Phase { kGround, kTakeoff, kLeg, kHover, kLand, kSwap, kDone };

const char* PhaseName(Phase p) {
  switch (p) {
    case Phase::kGround: return "ground";
    case Phase::kTakeoff: return "takeoff";
    case Phase::kLeg: return "leg";
    case Phase::kHover: return "hover";
    case Phase::kLand: return "land";
    case Phase::kSwap: return "swap";
    case Phase::kDone: return "done";
  }
  return "?";
}

/// Running sums of the seed's error and speed figures.
struct Sums {
  double err = 0, err_sq = 0, alt_err = 0, alt_err_sq = 0, alt = 0;
  double est_err = 0;  ///< horizontal error of the estimate from the reference
  long err_n = 0;
  double speed = 0, wind = 0;
  long speed_n = 0, wind_n = 0;
};

/// One plan flown in the loop: a phase machine stepped at the physics rate
/// (seed §5.1), with the operator's rules: return at the reserve or on an
/// abort, swap packs between sorties, land where it is when the pack is
/// empty.
class PlanFlight {
 public:
  PlanFlight(const mission::FlightPlan& plan, const mission::Vehicle& vehicle,
             const SimulationOptions& o, double reserve_fraction, unsigned seed,
             const RouteFn& route)
      : plan_(plan),
        v_(vehicle),
        o_(o),
        reserve_(reserve_fraction),
        route_(route),
        // On the ground facing the survey heading, so the camera's footprint
        // lies across the flight lines as the plan assumes.
        loop_(vehicle.platform.physics, o, seed, Vector3d::Zero(), false, plan.yaw_rad),
        hover_w_(PowerW(vehicle.platform.physics,
                        vehicle.platform.physics.mass_kg * kGravityMps2, 0.0, 0.0)) {
    if (auto it = o.abort_at_s.find(vehicle.id); it != o.abort_at_s.end()) abort_at_s_ = it->second;
    log_.vehicle = vehicle.id;
    log_.controller = o.controller;
    log_.origin = plan.waypoints.front().utm;
    seg_.yaw = plan.yaw_rad;
    log_.metrics.photos_planned = plan.PhotoCount();
    log_.metrics.setup_time_s = o.setup_time_s;
  }

  FlightLog Run();

 private:
  Vector3d Local(const mission::Waypoint& w) const {
    return Vector3d(w.utm.x() - log_.origin.x(), w.utm.y() - log_.origin.y(), w.altitude_m);
  }
  mission::Utm Utm(const Vector3d& p) const { return log_.origin + p.head<2>(); }
  bool Airborne() const {
    return phase_ == Phase::kTakeoff || phase_ == Phase::kLeg || phase_ == Phase::kHover ||
           phase_ == Phase::kLand;
  }
  std::string At(double t) const { return "at t = " + Fixed(t, 0) + " s"; }

  // The phases, one physics step each.
  void Ground(double t);
  void TakeOff(double t);
  void Leg(double t);
  void Hover(double t);
  void Land(double t);
  void Swap(double t);
  // What they start.
  void StartLeg(const Vector3d& to, double t);
  void StartClimb(double t, double altitude_m);
  void StartDescent(double t, double speed_mps);
  void FlyTo(size_t waypoint, double t);
  void NextTransitLeg(double t);
  void Advance(double t);
  void Capture(double t);
  void Touchdown(double t);
  // The operator's rules.
  void GoHome(double t, bool resume);
  double HomeM() const;
  double CriticalWh() const;
  double BudgetPowerW(double t) const;
  double DescentBudgetWh(double t) const;
  double HomeBudgetWh(double t) const;
  void CheckCritical(double t);
  void CheckReserve(double t);
  void CheckBattery(double t);
  void CheckAbort(double t);
  // Bookkeeping.
  void Measure(double t);
  void Record(double t);
  void Finish(double t);
  void MeasureEnergy();

  const mission::FlightPlan& plan_;
  const mission::Vehicle& v_;
  const SimulationOptions& o_;
  double reserve_;
  const RouteFn& route_;
  VehicleLoop loop_;
  FlightLog log_;
  Phase phase_ = Phase::kGround;
  Segment seg_;
  size_t next_wp_ = 0;               ///< the plan waypoint being flown to
  std::deque<Vector3d> transit_;     ///< corners before reaching next_wp_
  bool in_transit_ = false;
  bool returning_ = false;           ///< going home: photos are not taken
  long resume_wp_ = -1;              ///< after a reserve return, where to go on
  double hover_since_ = -1, settled_since_ = -1, swap_until_ = 0;
  double abort_at_s_ = -1;
  double airborne_s_ = 0, grounded_s_ = 0;  ///< time in the air, and on the ground before the end
  bool empty_reported_ = false, critical_reported_ = false;
  int sortie_ = 0;
  double pack_start_wh_ = 0, worst_pack_pct_ = 0, sortie_since_ = 0;
  /// The hover power at the platform's weight, W: the budgets' floor, asked
  /// every physics step.
  const double hover_w_;
  Sums sums_;
  Vector3d last_pos_ = Vector3d::Zero();
  double next_log_ = 0.0;
};

void PlanFlight::StartLeg(const Vector3d& to, double t) {
  seg_.a = seg_.b;
  seg_.b = to;
  seg_.t0 = t;
  seg_.vmax = std::min(plan_.speed_mps, v_.platform.max_speed_mps);
  seg_.amax = o_.max_accel_mps2;
  phase_ = Phase::kLeg;
}

void PlanFlight::StartClimb(double t, double altitude_m) {
  const Vector3d here = loop_.state().position;
  seg_.a = Vector3d(here.x(), here.y(), 0.0);
  seg_.b = Vector3d(here.x(), here.y(), altitude_m);
  seg_.t0 = t;
  seg_.vmax = mission::kClimbSpeedMps;
  seg_.amax = mission::kVerticalAccelMps2;
  phase_ = Phase::kTakeoff;
  ++sortie_;
  pack_start_wh_ = loop_.battery().UsedWh();
  sortie_since_ = t;
}

void PlanFlight::StartDescent(double t, double speed_mps) {
  seg_.a = seg_.b;
  seg_.b = Vector3d(seg_.a.x(), seg_.a.y(), 0.0);
  seg_.t0 = t;
  seg_.vmax = speed_mps;
  seg_.amax = mission::kVerticalAccelMps2;
  phase_ = Phase::kLand;
}

/// To plan waypoint `waypoint` by the route's corners, at the present
/// altitude (a landing site: above it, then down).
void PlanFlight::FlyTo(size_t waypoint, double t) {
  next_wp_ = waypoint;
  const double z = seg_.b.z();
  transit_.clear();
  if (route_) {
    for (const mission::Utm& c : route_(Utm(seg_.b), plan_.waypoints[waypoint].utm)) {
      transit_.push_back(Vector3d(c.x() - log_.origin.x(), c.y() - log_.origin.y(), z));
    }
  }
  in_transit_ = true;
  NextTransitLeg(t);
}

void PlanFlight::NextTransitLeg(double t) {
  if (!transit_.empty()) {
    const Vector3d corner = transit_.front();
    transit_.pop_front();
    StartLeg(corner, t);
    return;
  }
  in_transit_ = false;
  const mission::Waypoint& w = plan_.waypoints[next_wp_];
  Vector3d target = Local(w);
  if (w.action == WaypointAction::kLand || returning_) target.z() = seg_.b.z();
  StartLeg(target, t);
}

/// On to the plan's next waypoint (its legs were planned clear of zones).
void PlanFlight::Advance(double t) {
  ++next_wp_;
  if (next_wp_ >= plan_.waypoints.size()) {
    phase_ = Phase::kDone;
    return;
  }
  const mission::Waypoint& w = plan_.waypoints[next_wp_];
  Vector3d target = Local(w);
  if (w.action == WaypointAction::kLand) target.z() = seg_.b.z();  // there, then down
  StartLeg(target, t);
}

void PlanFlight::Ground(double t) {
  loop_.Idle(t);
  if (t >= plan_.start_delay_s) StartClimb(t, plan_.waypoints.front().altitude_m);
}

void PlanFlight::TakeOff(double t) {
  loop_.Step(t, [this](double tt) { return seg_.At(tt); });
  if (t - seg_.t0 < seg_.Duration() ||
      std::abs(loop_.estimate().position.z() - seg_.b.z()) >= 1.0) {
    return;
  }
  if (resume_wp_ >= 0) {
    const size_t wp = static_cast<size_t>(resume_wp_);
    resume_wp_ = -1;
    FlyTo(wp, t);
  } else {
    Advance(t);
  }
}

void PlanFlight::Leg(double t) {
  loop_.Step(t, [this](double tt) { return seg_.At(tt); });
  sums_.speed += loop_.state().velocity.head<2>().norm();
  ++sums_.speed_n;
  log_.metrics.effective_time_s += loop_.dt();
  if (t - seg_.t0 < seg_.Duration()) return;
  if (in_transit_) {
    NextTransitLeg(t);
    return;
  }
  const mission::Waypoint& w = plan_.waypoints[next_wp_];
  if (w.action == WaypointAction::kLand) {
    StartDescent(t, mission::kDescentSpeedMps);
  } else if (w.action == WaypointAction::kPhoto && !returning_) {
    phase_ = Phase::kHover;
    hover_since_ = t;
    settled_since_ = -1.0;
  } else {
    Advance(t);
  }
}

void PlanFlight::Hover(double t) {
  loop_.Step(t, [this](double tt) { return seg_.At(tt); });
  log_.metrics.hover_time_s += loop_.dt();
  const mission::Waypoint& w = plan_.waypoints[next_wp_];
  const Estimate& est = loop_.estimate();
  const bool settled = (est.position - seg_.b).norm() < o_.waypoint_radius_m &&
                       est.velocity.norm() < o_.settle_speed_mps;
  if (settled && settled_since_ < 0) settled_since_ = t;
  if (!settled && settled_since_ >= 0 && t - settled_since_ < w.hold_s) settled_since_ = -1;
  const bool timed_out = t - hover_since_ > kSettleTimeoutS;
  if (!((settled_since_ >= 0 && t - settled_since_ >= w.hold_s) || timed_out)) return;
  if (timed_out) {
    log_.warnings.push_back(v_.id + ": photo " + std::to_string(log_.metrics.photos) +
                            " taken without settling within " + Fixed(kSettleTimeoutS, 0) +
                            " s at t = " + Fixed(t, 1) + " s");
  }
  Capture(t);
  Advance(t);
}

void PlanFlight::Capture(double t) {
  CaptureEvent c;
  c.vehicle = v_.id;
  c.index = log_.metrics.photos++;
  c.waypoint = static_cast<int>(next_wp_);
  c.t_s = t;
  const QuadState& s = loop_.state();
  c.true_utm = Utm(s.position);
  c.true_altitude_m = s.position.z();
  c.true_rpy = EulerOf(s.attitude);
  c.true_velocity = s.velocity;
  const RawReadings& raw = loop_.raw();
  c.measured_utm = log_.origin + raw.gps_position.head<2>();
  // Altitude from the barometer (GPS altitude is three times worse).
  c.measured_altitude_m = raw.baro_altitude_m;
  c.measured_rpy = raw.ahrs_rpy;
  log_.captures.push_back(c);
}

void PlanFlight::Land(double t) {
  loop_.Step(t, [this](double tt) { return seg_.At(tt); });
  if (loop_.state().position.z() < 0.05 && t - seg_.t0 >= seg_.Duration()) Touchdown(t);
}

/// On the ground after a landing: the flight ends, or a pack is swapped
/// for the next sortie (planned, or to resume after a reserve return).
void PlanFlight::Touchdown(double t) {
  const double pack_pct =
      100.0 * (loop_.battery().UsedWh() - pack_start_wh_) / v_.platform.physics.battery_wh;
  worst_pack_pct_ = std::max(worst_pack_pct_, pack_pct);
  phase_ = Phase::kDone;
  if (log_.metrics.forced_landing || log_.metrics.aborted) return;
  const bool planned_sortie = next_wp_ + 1 < plan_.waypoints.size() &&
                              plan_.waypoints[next_wp_ + 1].action == WaypointAction::kTakeoff;
  if (!planned_sortie && resume_wp_ < 0) return;
  if (sortie_ >= v_.batteries) {
    log_.warnings.push_back(v_.id + ": landed " + At(t) + " after sortie " +
                            std::to_string(sortie_) + " with no battery left of its " +
                            std::to_string(v_.batteries) + "; " +
                            std::to_string(log_.metrics.photos_planned - log_.metrics.photos) +
                            " photos not taken");
    return;
  }
  phase_ = Phase::kSwap;
  swap_until_ = t + o_.battery_swap_s;
}

void PlanFlight::Swap(double t) {
  loop_.Idle(t);
  if (t < swap_until_) return;
  log_.metrics.sortie_energy_wh.push_back(loop_.battery().UsedWh());
  loop_.SwapBattery();
  returning_ = false;
  if (resume_wp_ < 0) {
    ++next_wp_;  // the plan's take-off of the next sortie
    StartClimb(t, plan_.waypoints[next_wp_].altitude_m);
  } else {
    // Back up to the survey altitude (next_wp_ is the landing it came
    // down at), then on to where it stopped.
    StartClimb(t, plan_.waypoints.front().altitude_m);
  }
}

/// Home by the route, at the vehicle's own altitude; `resume`: go on from
/// here on the next pack.
void PlanFlight::GoHome(double t, bool resume) {
  returning_ = true;
  resume_wp_ = resume ? static_cast<long>(next_wp_) : -1;
  size_t land = next_wp_;
  while (land + 1 < plan_.waypoints.size() &&
         plan_.waypoints[land].action != WaypointAction::kLand) {
    ++land;
  }
  seg_.b = loop_.state().position;
  FlyTo(land, t);
}

/// How far the vehicle is from its landing site, horizontally.
double PlanFlight::HomeM() const {
  return (Utm(loop_.state().position) - plan_.waypoints.back().utm).norm();
}

/// The pack's critical level, Wh.
double PlanFlight::CriticalWh() const {
  return o_.critical_battery_pct / 100.0 * v_.platform.physics.battery_wh;
}

double PlanFlight::BudgetPowerW(double t) const {
  const double airborne_s = t - sortie_since_;
  const double mean_w = airborne_s > kMeanPowerAfterS
                            ? (loop_.battery().UsedWh() - pack_start_wh_) * 3600.0 / airborne_s
                            : 0.0;
  return std::max(hover_w_, mean_w) * kBudgetPowerMargin;
}

/// The energy to come down from here at the descent speed.
double PlanFlight::DescentBudgetWh(double t) const {
  const double z = std::max(0.0, loop_.state().position.z());
  return BudgetPowerW(t) * (z / mission::kDescentSpeedMps + kDescentSettleS) / 3600.0;
}

/// At the critical level, with the descent's energy above it, the vehicle
/// lands where it is (already landing: it goes on): an error either way.
void PlanFlight::CheckCritical(double t) {
  if (critical_reported_ || loop_.battery().RemainingWh() > CriticalWh() + DescentBudgetWh(t)) return;
  critical_reported_ = true;
  VehicleMetrics& m = log_.metrics;
  m.critical_battery = true;
  const bool landing = phase_ == Phase::kLand;
  log_.errors.push_back(v_.id + ": battery at its critical level (" +
                        Fixed(o_.critical_battery_pct, 0) + " %, simulation.critical_battery_pct, " +
                        "with the descent's energy kept above it) " + At(t) + " in the air, " +
                        Fixed(HomeM(), 0) + " m from its landing site, after " +
                        std::to_string(m.photos) + " of " + std::to_string(m.photos_planned) +
                        " photos; " + (landing ? "it was already coming down" :
                                                 "forced landing where it was") +
                        ". The plan asks more than its battery holds: plan again with more "
                        "batteries or a smaller share");
  if (landing) return;
  m.forced_landing = true;
  transit_.clear();
  in_transit_ = false;
  seg_.b = loop_.state().position;
  StartDescent(t, mission::kDescentSpeedMps);
}

/// The energy to fly home from here and come down there above the
/// critical level.
double PlanFlight::HomeBudgetWh(double t) const {
  const double speed_mps = std::min(plan_.speed_mps, v_.platform.max_speed_mps);
  return BudgetPowerW(t) * HomeM() / speed_mps / 3600.0 + DescentBudgetWh(t) + CriticalWh();
}

/// Home at the reserve, or sooner when the pack holds no more than the way
/// home needs (a descent from high up in a strong wind can need more).
void PlanFlight::CheckReserve(double t) {
  if (returning_ || (phase_ != Phase::kLeg && phase_ != Phase::kHover)) return;
  const double left_wh = loop_.battery().RemainingWh();
  const double home_wh = HomeBudgetWh(t);
  const bool at_reserve = loop_.battery().Remaining() < reserve_;
  if (!at_reserve && left_wh > home_wh) return;
  VehicleMetrics& m = log_.metrics;
  m.returned_home = true;
  const bool resume = sortie_ < v_.batteries;
  const std::string why =
      at_reserve ? "at the " + Fixed(reserve_ * 100, 0) + " % reserve"
                 : "at " + Fixed(100.0 * left_wh / v_.platform.physics.battery_wh, 0) +
                       " %, what the way home and the descent need";
  log_.warnings.push_back(v_.id + ": battery " + why + " " + At(t) + " after " +
                          std::to_string(m.photos) + " of " + std::to_string(m.photos_planned) +
                          " photos; returning home" + (resume ? " to swap it and resume" : ""));
  GoHome(t, resume);
}

/// The critical level, then the reserve; an empty pack in the air means
/// the descent's budget fell short, which no operator may let happen.
void PlanFlight::CheckBattery(double t) {
  CheckCritical(t);
  if (loop_.battery().Remaining() <= 0.0 && !empty_reported_) {
    empty_reported_ = true;
    log_.errors.push_back(v_.id + ": battery empty " + At(t) + " in the air, " +
                          Fixed(loop_.state().position.z(), 0) + " m up, after its critical "
                          "level: the descent drew more than was kept for it");
  }
  CheckReserve(t);
}

void PlanFlight::CheckAbort(double t) {
  if (abort_at_s_ < 0 || t < abort_at_s_ || log_.metrics.aborted) return;
  if (!Airborne() && phase_ != Phase::kGround && phase_ != Phase::kSwap) return;
  log_.metrics.aborted = true;
  log_.warnings.push_back(v_.id + ": aborted by the operator " + At(t) + " (simulation.abort_at_s)" +
                          " after " + std::to_string(log_.metrics.photos) + " of " +
                          std::to_string(log_.metrics.photos_planned) + " photos" +
                          (Airborne() ? "; returning home" : "; it stays on the ground"));
  if (!Airborne()) {
    phase_ = Phase::kDone;
  } else if (phase_ != Phase::kLand) {
    GoHome(t, false);
  }
}

/// Divergence, the path flown and the seed's error figures.
void PlanFlight::Measure(double t) {
  const QuadState& s = loop_.state();
  const Reference r = seg_.At(t);
  const std::string why = loop_.Diverged(r.position);
  if (!why.empty()) {
    throw Error(ErrorSource::kSimulate, "vehicle " + v_.id + ": the " + o_.controller +
                                   " controller diverged at t = " + Fixed(t, 2) + " s during " +
                                   PhaseName(phase_) + " to waypoint " + std::to_string(next_wp_) +
                                   " (" + why + "); check simulation.gains", ExitCode::kStageFailed);
  }
  VehicleMetrics& m = log_.metrics;
  m.path_length_m += (s.position - last_pos_).norm();
  sums_.wind += loop_.wind().norm();
  m.wind_max_mps = std::max(m.wind_max_mps, loop_.wind().norm());
  ++sums_.wind_n;
  if (phase_ != Phase::kLeg && phase_ != Phase::kHover) return;
  const double e = (s.position.head<2>() - r.position.head<2>()).norm();
  const double he = std::abs(s.position.z() - r.position.z());
  sums_.err += e;
  sums_.err_sq += e * e;
  // What the vehicle's own log would show (seed Table VII): its estimate.
  sums_.est_err += (loop_.estimate().position.head<2>() - r.position.head<2>()).norm();
  m.position_error_max_m = std::max(m.position_error_max_m, e);
  sums_.alt_err += he;
  sums_.alt_err_sq += he * he;
  if (he > m.altitude_error_max_m) {
    m.altitude_error_max_m = he;
    m.altitude_error_max_at_s = t;
  }
  sums_.alt += s.position.z();
  ++sums_.err_n;
}

void PlanFlight::Record(double t) {
  last_pos_ = loop_.state().position;
  if (t + 1e-9 < next_log_) return;
  next_log_ += 1.0 / o_.log_rate_hz;
  const QuadState& s = loop_.state();
  const Reference r = seg_.At(t);
  const double e = (s.position.head<2>() - r.position.head<2>()).norm();
  log_.rows.push_back({t, PhaseName(phase_), s.position, r.position, e, s.velocity.norm(),
                       EulerOf(s.attitude), loop_.wind(), 100.0 * loop_.battery().Remaining(),
                       loop_.power_w(), std::max(1, sortie_)});
}

void PlanFlight::Finish(double t) {
  const QuadState& s = loop_.state();
  log_.rows.push_back({t, "done", s.position, s.position, 0.0, 0.0, EulerOf(s.attitude),
                       loop_.wind(), 100.0 * loop_.battery().Remaining(), 0.0,
                       std::max(1, sortie_)});
  VehicleMetrics& m = log_.metrics;
  const double altitude = plan_.waypoints.front().altitude_m;
  if (sums_.err_n > 0) {
    m.position_error_mean_m = sums_.err / sums_.err_n;
    m.position_error_rmse_m = std::sqrt(sums_.err_sq / sums_.err_n);
    m.mean_altitude_m = sums_.alt / sums_.err_n;
    m.altitude_error_rmse_m = std::sqrt(sums_.alt_err_sq / sums_.err_n);
    m.height_error_abs_mean_pct = 100.0 * (sums_.alt_err / sums_.err_n) / altitude;
    m.altitude_error_pct = 100.0 * std::abs(m.mean_altitude_m - altitude) / altitude;
    m.position_error_pct = 100.0 * m.position_error_mean_m / altitude;
    m.position_error_estimate_pct = 100.0 * (sums_.est_err / sums_.err_n) / altitude;
  }
  // Even a controller that does not diverge can leave its altitude (an
  // attitude oscillation makes the mixer add thrust): say so.
  if (m.altitude_error_max_m > kAltitudeWarningM) {
    log_.warnings.push_back(v_.id + " left its planned altitude by " +
                            Fixed(m.altitude_error_max_m, 1) + " m at t = " +
                            Fixed(m.altitude_error_max_at_s, 1) +
                            " s; the controller is near its limits (simulation.gains)");
  }
  m.mean_speed_mps = sums_.speed_n ? sums_.speed / sums_.speed_n : 0.0;
  m.wind_mean_mps = sums_.wind_n ? sums_.wind / sums_.wind_n : 0.0;
  m.coverage_time_s = m.effective_time_s + m.hover_time_s;
  m.grounded_time_s = m.setup_time_s + grounded_s_;
  m.mission_time_s = m.grounded_time_s + m.coverage_time_s;
  m.elapsed_time_s = m.setup_time_s + t;
  m.airborne_time_s = airborne_s_;
  MeasureEnergy();
}

/// Every pack's energy and their sum; the share of the pack that worked
/// hardest.
void PlanFlight::MeasureEnergy() {
  VehicleMetrics& m = log_.metrics;
  if (sortie_ > static_cast<int>(m.sortie_energy_wh.size())) {
    m.sortie_energy_wh.push_back(loop_.battery().UsedWh());
  }
  m.energy_wh = 0.0;
  for (double wh : m.sortie_energy_wh) m.energy_wh += wh;
  m.sorties = sortie_;
  const double pack_pct =
      100.0 * (loop_.battery().UsedWh() - pack_start_wh_) / v_.platform.physics.battery_wh;
  m.battery_used_pct = std::max(worst_pack_pct_, pack_pct);
}

FlightLog PlanFlight::Run() {
  if (o_.wind.speed_mps + o_.wind.gust_mps > v_.platform.wind_load_mps) {
    log_.warnings.push_back(v_.id + ": wind of " + Fixed(o_.wind.speed_mps, 1) + " m/s" +
                            (o_.wind.gust_mps > 0 ? " with gusts of " + Fixed(o_.wind.gust_mps, 1) + " m/s" : "") +
                            " exceeds the " + v_.platform.name + "'s wind load of " +
                            Fixed(v_.platform.wind_load_mps, 1) + " m/s");
  }
  const double t_end = o_.max_time_s + plan_.start_delay_s;
  const double dt = loop_.dt();
  double t = 0.0;
  for (; t < t_end && phase_ != Phase::kDone; t += dt) {
    CheckAbort(t);
    switch (phase_) {
      case Phase::kGround: Ground(t); break;
      case Phase::kTakeoff: TakeOff(t); break;
      case Phase::kLeg: Leg(t); break;
      case Phase::kHover: Hover(t); break;
      case Phase::kLand: Land(t); break;
      case Phase::kSwap: Swap(t); break;
      case Phase::kDone: break;
    }
    if (phase_ == Phase::kDone) break;
    if (Airborne()) {
      airborne_s_ += dt;
      Measure(t);
      CheckBattery(t);
    } else {
      grounded_s_ += dt;
    }
    Record(t);
  }
  if (phase_ != Phase::kDone) {
    log_.warnings.push_back(v_.id + ": simulation stopped at simulation.max_time_s = " +
                            Fixed(o_.max_time_s, 0) + " s before the flight ended");
  }
  Finish(t);
  return std::move(log_);
}

}  // namespace

FlightLog FlyPlan(const mission::FlightPlan& plan, const mission::Vehicle& vehicle,
                  const SimulationOptions& o, double reserve_fraction, unsigned seed,
                  const RouteFn& route) {
  if (plan.waypoints.size() < 2) {
    throw Error(ErrorSource::kSimulate, "vehicle " + vehicle.id + ": the flight plan has no waypoints");
  }
  return PlanFlight(plan, vehicle, o, reserve_fraction, seed, route).Run();
}

}  // namespace fleetmap::control_sim
