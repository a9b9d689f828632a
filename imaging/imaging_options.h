#pragma once
#include <string>

namespace fleetmap::imaging {

/// Options of the synthetic photos (YAML section `imaging`).
struct CaptureOptions {
  double truth_gsd_m = 0.01;   ///< ground-truth raster resolution
  double row_spacing_m = 2.5;  ///< vine row spacing
  double row_angle_deg = 0.0;  ///< row direction, clockwise from north
  int jpeg_quality = 90;

  bool IsValid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (!(truth_gsd_m > 0)) return fail("truth_gsd_m must be > 0");
    if (!(row_spacing_m > 0)) return fail("row_spacing_m must be > 0");
    if (jpeg_quality < 1 || jpeg_quality > 100) {
      return fail("jpeg_quality must be in 1..100");
    }
    return true;
  }
};

/// Options of the orthomosaic (YAML section `mosaic`).
struct MosaicOptions {
  double gsd_m = 0.0;         ///< output resolution; 0 = the cameras' GSD
  int neighbours = 8;         ///< k nearest geotags to match each photo with
  std::string features = "sift";

  bool IsValid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (!(gsd_m >= 0)) return fail("gsd_m must be >= 0");
    if (neighbours < 1) return fail("neighbours must be >= 1");
    return true;
  }
};

}  // namespace fleetmap::imaging
