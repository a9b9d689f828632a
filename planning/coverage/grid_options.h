#pragma once
#include <string>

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

std::string ToString(GridMode mode);
std::string ToString(Separation separation);

/// Options for discretising the field (YAML section `grid`).
struct GridOptions {
  GridMode mode = GridMode::kFootprint;
  int rows = 10;                 ///< kFixed only
  int cols = 10;                 ///< kFixed only
  double front_overlap = 0.6;    ///< along-track photo overlap, [0, 1)
  double side_overlap = 0.4;     ///< cross-track photo overlap, [0, 1)
  bool optimise_angle = true;    ///< choose the grid angle (`angle_deg: auto`)
  double angle_deg = 0.0;        ///< grid rotation from east, when fixed
  Separation separation = Separation::kStrips;
  double min_separation_m = 10.0;  ///< kAltitude: closest allowed approach
  double layer_spacing_m = 5.0;    ///< kAltitude: altitude step between layers
  /// Navigation error the planned separation covers, m: planned flights
  /// keep min_separation_m after each pair's horizontal distance is reduced
  /// by the horizontal margin and its height difference by the vertical.
  /// Defaults (`auto`): 2 x (GPS 2 sigma + 1 m of tracking) across, 2 x
  /// (barometer 2 sigma + 0.5 m) up (the mission loader fills them in).
  double separation_margin_m = 8.0;
  double vertical_margin_m = 2.2;
  /// Closest a planned leg comes to a no-fly zone, m (less only where the
  /// leg's own end is closer: then no closer than that end). 10 m: GPS
  /// error (1.5 m, 1 sigma, slowly varying) and tracking took a Mendoza
  /// vehicle 4 m inside a 5 m margin in simulation.
  double no_fly_margin_m = 10.0;
  /// How far the geofence in each .plan lies outside the field and the
  /// vehicle's flight, m.
  double fence_margin_m = 20.0;
  long max_cells = 5'000'000;      ///< refuse grids larger than this

  bool IsValid(std::string* why) const;
};

}  // namespace fleetmap::planning
