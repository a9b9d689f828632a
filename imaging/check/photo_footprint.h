#pragma once
#include <array>
#include <optional>
#include <vector>

#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// The ground a photo sees on a flat field: its image corners (top left,
/// top right, bottom right, bottom left) on the plane `height_m` below the
/// camera, in the photo set's UTM metres.
struct GroundFootprint {
  std::array<Eigen::Vector2d, 4> corners;
  double height_m = 0.0;  ///< camera above the ground
  double gsd_m = 0.0;     ///< at the image centre
  double heading_deg = 0.0;
  double tilt_deg = 0.0;  ///< optical axis from the vertical (0 when the photo gives no attitude)
};

/// The footprint of `photo` looking along `heading_deg` (clockwise from
/// north, the image top forward), tilted by its gimbal angles when it has
/// them; nullopt when a corner's ray misses the ground (an oblique photo
/// that sees the horizon).
std::optional<GroundFootprint> FootprintOf(const Photo& photo, double heading_deg, double height_m);

/// Clockwise from north, degrees in [0, 360), of the ground direction `d`
/// (east, north).
double CompassDeg(const Eigen::Vector2d& d);

/// Each photo's heading: its own where it has one, else the direction of
/// travel to the next photo in capture order (the previous for the last),
/// degrees clockwise from north.
std::vector<double> PhotoHeadingsDeg(const PhotoSet& set);

}  // namespace fleetmap::imaging
