#pragma once
#include <optional>
#include <string>

#include "imaging/exif_tags.h"
#include "mission/camera.h"

namespace fleetmap::imaging {

/// A photo's starting intrinsics, for its pixels as stored (before the EXIF
/// Orientation turns them), and where they came from.
struct FocalEstimate {
  double focal_px = 0.0;  ///< along the stored image's x axis
  double aspect = 1.0;    ///< fy / fx
  std::string source;     ///< "focal-plane resolution", "35 mm equivalent", ...
};

/// The intrinsics' tags of a photo taken with camera `c`: make, model,
/// focal length, sensor size (written as focal-plane resolution) and size.
/// The 35 mm equivalent is the focal length scaled by 36 mm over the
/// sensor's width, to the nearest mm, as OpenDroneMap (OpenSfM) reads it:
/// focal / image long side = FocalLengthIn35mmFilm / 36.
PhotoTags CameraTags(const mission::Camera& c);

/// The focal length in pixels of an image whose data is `width_px` x
/// `height_px`: always from the decoded size, never from EXIF's pixel
/// dimensions (a resized photo keeps the camera's). In turn:
/// FocalLength with the sensor width from FocalPlaneXResolution (scaled by
/// the EXIF width it refers to); FocalLengthIn35mmFilm (over 36 mm, on the
/// long side); FocalLength with
/// the built-in camera table; FocalLength with `sensor_width_mm` (the
/// mission file's `mosaic.sensor_width_mm` or `--sensor-width-mm`, 0 =
/// none); the mission's camera when its width is the photo's. nullopt,
/// with `why`, when none applies.
std::optional<FocalEstimate> EstimateFocal(const PhotoTags& tags, int width_px, int height_px,
                                           double sensor_width_mm,
                                           const std::optional<mission::Camera>& camera,
                                           std::string* why);

}  // namespace fleetmap::imaging
