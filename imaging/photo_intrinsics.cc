#include "imaging/photo_intrinsics.h"

#include <algorithm>
#include <cmath>

#include "imaging/camera_table.h"
#include "core/text_format.h"

namespace fleetmap::imaging {
namespace {

constexpr double kFullFrameWidthMm = 36.0;  // 36 x 24 mm film, its long side

// f for a sensor `sensor_mm` wide imaged onto the stored image's long side.
FocalEstimate FromSensorWidth(double focal_mm, double sensor_mm, int width_px, int height_px,
                              const char* source) {
  return {focal_mm / sensor_mm * std::max(width_px, height_px), 1.0, source};
}

}  // namespace

PhotoTags CameraTags(const mission::Camera& c) {
  PhotoTags t;
  t.make = c.make;
  t.model = c.model;
  t.focal_length_mm = c.focal_length_mm;
  t.focal_length_35mm = std::round(c.focal_length_mm * kFullFrameWidthMm / c.sensor_width_mm);
  t.sensor_width_mm = c.sensor_width_mm;
  t.sensor_height_mm = c.sensor_height_mm;
  t.width_px = c.width_px;
  t.height_px = c.height_px;
  return t;
}

std::optional<FocalEstimate> EstimateFocal(const PhotoTags& t, int width_px, int height_px,
                                           double sensor_width_mm,
                                           const std::optional<mission::Camera>& camera,
                                           std::string* why) {
  if (t.focal_length_mm > 0 && t.sensor_width_mm > 0) {
    // The focal-plane resolution counts the pixels of EXIF's width over the
    // sensor; a photo resized since keeps that width, so the sensor's size
    // in mm is what carries over, not its pixels.
    FocalEstimate e{t.focal_length_mm / t.sensor_width_mm * width_px, 1.0,
                    "focal-plane resolution"};
    if (t.sensor_height_mm > 0) {
      e.aspect = (t.focal_length_mm / t.sensor_height_mm * height_px) / e.focal_px;
    }
    return e;
  }
  if (t.focal_length_35mm > 0) {
    return FromSensorWidth(t.focal_length_35mm, kFullFrameWidthMm, width_px, height_px,
                           "35 mm equivalent");
  }
  if (t.focal_length_mm > 0) {
    if (const double table = KnownSensorWidthMm(t.make, t.model); table > 0) {
      return FromSensorWidth(t.focal_length_mm, table, width_px, height_px, "camera table");
    }
    if (sensor_width_mm > 0) {
      return FromSensorWidth(t.focal_length_mm, sensor_width_mm, width_px, height_px,
                             "sensor_width_mm");
    }
  }
  if (camera && camera->width_px == width_px) {
    FocalEstimate e{camera->FocalPx(), 1.0, "mission camera"};
    e.aspect = (camera->focal_length_mm / camera->sensor_height_mm * camera->height_px) / e.focal_px;
    return e;
  }
  if (t.focal_length_mm > 0) {
    *why = "EXIF gives the focal length (" + Fixed(t.focal_length_mm, 2) +
           " mm) but not the sensor's size, and the camera '" + Printable(t.make + " " + t.model) +
           "' is not in fleetmap's table: give --sensor-width-mm (or mosaic.sensor_width_mm)";
  } else {
    *why = "no focal length in EXIF and no camera configured";
  }
  return std::nullopt;
}

}  // namespace fleetmap::imaging
