#include "control_sim/wind.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fleetmap::control_sim {
namespace {
constexpr double kFt = 0.3048;
}

double MeanWindAt(double wind20_mps, double height_m) {
  // MIL-F-8785C: W(h) = W20 ln(h / z0) / ln(20 / z0), z0 = 0.15 ft.
  const double h_ft = std::max(height_m / kFt, 1.0);
  return wind20_mps * std::log(h_ft / 0.15) / std::log(20.0 / 0.15);
}

DrydenScales DrydenAt(double wind20_mps, double height_m) {
  const double h_ft = std::clamp(height_m / kFt, 10.0, 1000.0);
  DrydenScales s;
  s.sigma_w = 0.1 * wind20_mps;
  s.sigma_u = s.sigma_v = s.sigma_w / std::pow(0.177 + 0.000823 * h_ft, 0.4);
  s.length_w = h_ft * kFt;
  s.length_u = s.length_v = h_ft / std::pow(0.177 + 0.000823 * h_ft, 1.2) * kFt;
  return s;
}

DrydenWind::DrydenWind(const WindOptions& options, unsigned seed) : o_(options), rng_(seed) {
  // direction_deg is where the wind comes from, clockwise from north.
  const double from = options.direction_deg * std::numbers::pi / 180.0;
  dir_ = -Eigen::Vector2d(std::sin(from), std::cos(from));
  std::exponential_distribution<double> first(1.0 / std::max(1.0, o_.gust_period_s));
  next_gust_ = first(rng_);
}

Eigen::Vector3d DrydenWind::MeanWind(const Eigen::Vector3d& position) const {
  const double mean = MeanWindAt(o_.speed_mps, std::max(position.z(), 1.0));
  return {dir_.x() * mean, dir_.y() * mean, 0.0};
}

Eigen::Vector3d DrydenWind::Step(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                 double dt) {
  t_ += dt;
  const double h = std::max(position.z(), 1.0);
  Eigen::Vector3d wind = MeanWind(position);
  turb_.setZero();
  if (o_.turbulence && o_.speed_mps > 0) {
    const DrydenScales s = DrydenAt(o_.speed_mps, h);
    // The airspeed through the mean air, once: with the turbulence in it,
    // a gust would shorten its own time scale and feed on itself.
    const double V = std::max((velocity - wind).norm(), 1.0);
    // u: H(s) = sigma sqrt(2L/(pi V)) / (1 + L/V s): an Ornstein-Uhlenbeck
    // process with time constant L/V, exact discretisation.
    const double a = std::exp(-V * dt / s.length_u);
    u_ = a * u_ + std::sqrt(1 - a * a) * s.sigma_u * normal_(rng_);
    // v, w: H(s) = sigma sqrt(L/(pi V)) (1 + sqrt3 L/V s) / (1 + L/V s)^2,
    // as x' = A x + B n, y = C x with a double pole at -V/L, integrated with
    // the physics step (dt << L/V) from white noise of unit intensity.
    auto second_order = [&](Eigen::Vector2d& x, double sigma, double L) {
      const double p = V / L;
      const double k = sigma * std::sqrt(L / (std::numbers::pi * V));
      // Controllable canonical form of (1 + sqrt3 s/p) / (1 + s/p)^2.
      const double noise = normal_(rng_) * std::sqrt(std::numbers::pi / dt);
      const Eigen::Vector2d dx(x[1], -p * p * x[0] - 2 * p * x[1] + noise);
      x += dt * dx;
      return k * (p * p * x[0] + std::sqrt(3.0) * p * x[1]);
    };
    const double v = second_order(v_, s.sigma_v, s.length_v);
    const double w = second_order(w_, s.sigma_w, s.length_w);
    turb_ = Eigen::Vector3d(dir_.x() * u_ - dir_.y() * v, dir_.y() * u_ + dir_.x() * v, w);
    wind += turb_;
  }
  if (o_.gust_mps > 0) {
    if (gust_start_ < 0 && t_ >= next_gust_) gust_start_ = t_;
    if (gust_start_ >= 0) {
      const double tau = t_ - gust_start_;
      if (tau <= gust_len_) {
        const double g = 0.5 * o_.gust_mps * (1 - std::cos(2 * std::numbers::pi * tau / gust_len_));
        wind.head<2>() += g * dir_;
      } else {
        gust_start_ = -1.0;
        std::exponential_distribution<double> gap(1.0 / std::max(1.0, o_.gust_period_s));
        next_gust_ = t_ + gap(rng_);
      }
    }
  }
  if (o_.slope_stream_mps != 0) {
    const double along = position.head<2>().dot(dir_);
    wind.z() += o_.slope_stream_mps * std::sin(2 * std::numbers::pi * along / o_.slope_length_m);
  }
  return wind;
}

std::unique_ptr<WindModel> MakeWind(const WindOptions& options, unsigned seed) {
  return std::make_unique<DrydenWind>(options, seed);
}

}  // namespace fleetmap::control_sim
