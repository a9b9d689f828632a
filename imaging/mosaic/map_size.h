#pragma once
#include <string>

namespace fleetmap::imaging {

/// The largest map fleetmap makes: 10 gigapixels (30 GB of RGB before
/// compression), and a million pixels on a side.
inline constexpr double kMaxMapPixels = 1e10;
inline constexpr double kMaxMapSidePx = 1e6;
/// The widest photo set mapped as one site, m: photos farther apart are two
/// sites (or geotags that lie), and their map would be mostly empty.
inline constexpr double kMaxPhotoSpanM = 100e3;

/// fleetmap::Error (exit 2) when a map of `width_m` x `height_m` at `gsd_m`
/// a pixel is past those limits, saying how large it would be and the
/// finest ground sampling distance that fits: the raster's size overflowed
/// (a "-2147483648 x -2147483648 dataset") or GDAL refused it after
/// minutes of work ("2437939200000 bytes necessary").
void RequireMapWithinLimits(double width_m, double height_m, double gsd_m);

}  // namespace fleetmap::imaging
