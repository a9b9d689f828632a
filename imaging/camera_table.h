#pragma once
#include <string>
#include <vector>

namespace fleetmap::imaging {

/// A camera whose sensor width fleetmap knows, for photos whose EXIF gives
/// a focal length in millimetres but neither the focal-plane resolution nor
/// the 35 mm equivalent.
struct KnownCamera {
  const char* make;       ///< as EXIF Make starts, case ignored
  const char* model;      ///< EXIF Model, case and spaces ignored
  const char* name;       ///< what people call it
  double sensor_width_mm; ///< the sensor's long side
};

/// The built-in table (listed in docs/imaging.md, "Cameras fleetmap knows").
const std::vector<KnownCamera>& KnownCameras();

/// The sensor width of the camera with this EXIF Make and Model, 0 when
/// the table does not have it.
double KnownSensorWidthMm(const std::string& make, const std::string& model);

}  // namespace fleetmap::imaging
