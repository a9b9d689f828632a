#pragma once
#include <Eigen/Core>
#include <memory>
#include <random>

#include "control_sim/simulation_options.h"

namespace fleetmap::control_sim {

/// Air velocity around a vehicle (a strategy chosen by the mission file).
class WindModel {
 public:
  virtual ~WindModel() = default;
  /// Advances the model by dt at a vehicle at `position` (ENU, m; z =
  /// height above ground) moving at `velocity` (ENU, m/s, over the ground);
  /// returns the air velocity (ENU, m/s).
  virtual Eigen::Vector3d Step(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                               double dt) = 0;
};

/// Turbulence intensities and scales of MIL-F-8785C / MIL-HDBK-1797 low
/// altitude (below 1000 ft), from the wind at 20 ft and the height.
struct DrydenScales {
  double sigma_u, sigma_v, sigma_w;  ///< m/s
  double length_u, length_v, length_w;  ///< m
};
DrydenScales DrydenAt(double wind20_mps, double height_m);

/// Mean wind at height: the MIL-F-8785C log profile from its 20 ft value.
double MeanWindAt(double wind20_mps, double height_m);

/// Mean wind (log profile) + Dryden turbulence (u along the mean wind:
/// first-order filter; v, w: second-order Dryden filters, all driven by
/// white noise and integrated at the physics step, their time scale the
/// length over the vehicle's speed through the mean air: frozen turbulence,
/// so the filters never feed on their own gusts) + 1-cosine gusts at
/// random times + a vertical slope stream varying along the wind.
/// Deterministic for a seed.
class DrydenWind : public WindModel {
 public:
  DrydenWind(const WindOptions& options, unsigned seed);
  Eigen::Vector3d Step(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                       double dt) override;
  /// The mean wind at `position` (ENU, m/s): the log profile along the
  /// wind's direction.
  Eigen::Vector3d MeanWind(const Eigen::Vector3d& position) const;
  /// The turbulence part of the last Step (body of the gust excluded).
  const Eigen::Vector3d& turbulence() const { return turb_; }

 private:
  WindOptions o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector2d dir_;          // unit vector the wind blows towards
  double u_ = 0.0;               // first-order state
  Eigen::Vector2d v_{0, 0}, w_{0, 0};  // second-order states
  Eigen::Vector3d turb_ = Eigen::Vector3d::Zero();
  double t_ = 0.0, next_gust_ = 0.0, gust_start_ = -1.0;
  double gust_len_ = 4.0;
};

/// A factory for the configured model (calm air when speed and gusts are 0).
std::unique_ptr<WindModel> MakeWind(const WindOptions& options, unsigned seed);

}  // namespace fleetmap::control_sim
