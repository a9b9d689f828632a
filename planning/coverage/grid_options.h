#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/option_schema.h"

namespace fleetmap::planning {

/// How the field is sampled into cells (seed §3.2).
enum class GridMode {
  kFootprint,  ///< cell = camera footprint shrunk by the overlaps
  kFixed,      ///< rows x cols over the field's bounding box (paper: 10 x 10)
};
/// How vehicles are kept apart.
enum class Separation {
  kStrips,    ///< border cells between sub-areas are never flown (the paper)
  kAltitude,  ///< no strips; each vehicle flies its own altitude layer
};

inline const std::vector<std::string>& GridModeNames() {
  static const std::vector<std::string> names = {"footprint", "fixed"};
  return names;
}
inline const std::vector<std::string>& SeparationNames() {
  static const std::vector<std::string> names = {"strips", "altitude"};
  return names;
}
std::string ToString(GridMode mode);
std::string ToString(Separation separation);

/// The navigation margins `auto` gives (grid.separation_margin_m,
/// vertical_margin_m): twice the 2-sigma sensor error plus the tracking
/// error (1 m across, 0.5 m up) of each of two vehicles.
double AutoSeparationMarginM(double gps_sigma_m);
double AutoVerticalMarginM(double baro_sigma_m);
/// The default sensors' (simulation.sensors), for margins left `auto` where
/// no mission resolves them.
inline constexpr double kDefaultGpsSigmaM = 1.5;
inline constexpr double kDefaultBaroSigmaM = 0.3;

/// Options for discretising the field (YAML section `grid`); the ranges and
/// meanings are in Schema().
struct GridOptions {
  GridMode mode = GridMode::kFootprint;
  int rows = 10;                 ///< kFixed only
  int cols = 10;                 ///< kFixed only
  double front_overlap = 0.6;    ///< along-track photo overlap, [0, 1)
  double side_overlap = 0.4;     ///< cross-track photo overlap, [0, 1)
  /// Grid rotation from east, degrees; nullopt (`auto`): chosen.
  std::optional<double> angle_deg;
  /// `auto`: the angles tried, this far apart over a quarter turn (then a
  /// tenth of it round the best), degrees; 0: the field's own angles alone.
  double angle_step_deg = 1.0;
  Separation separation = Separation::kStrips;
  double min_separation_m = 10.0;  ///< kAltitude: closest allowed approach
  double layer_spacing_m = 5.0;    ///< kAltitude: altitude step between layers
  /// Navigation error the planned separation covers, m: planned flights
  /// keep min_separation_m after each pair's horizontal distance is reduced
  /// by the horizontal margin and its height difference by the vertical.
  /// nullopt (`auto`): from the sensors (AutoSeparationMarginM,
  /// AutoVerticalMarginM; the mission loader fills them in).
  std::optional<double> separation_margin_m;
  std::optional<double> vertical_margin_m;
  /// The margins as planned: as given or resolved, else the default sensors'.
  double SeparationMarginM() const {
    return separation_margin_m.value_or(AutoSeparationMarginM(kDefaultGpsSigmaM));
  }
  double VerticalMarginM() const {
    return vertical_margin_m.value_or(AutoVerticalMarginM(kDefaultBaroSigmaM));
  }
  /// Closest a planned leg comes to a no-fly zone, m (less only where the
  /// leg's own end is closer: then no closer than that end). 10 m: GPS
  /// error (1.5 m, 1 sigma, slowly varying) and tracking took a Mendoza
  /// vehicle 4 m inside a 5 m margin in simulation.
  double no_fly_margin_m = 10.0;
  /// How far the geofence in each .plan lies outside the field and the
  /// vehicle's flight, m.
  double fence_margin_m = 20.0;
  long max_cells = 5'000'000;      ///< refuse grids larger than this

  /// The options' table: keys, ranges, defaults, meanings.
  static const OptionSchema<GridOptions>& Schema();
  /// Every option in its range (Schema); the reason in `*why` otherwise.
  bool IsValid(std::string* why) const;
};

}  // namespace fleetmap::planning
