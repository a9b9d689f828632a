#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "imaging/mosaic/compose/ortho.h"

namespace fleetmap::imaging {

/// A surveyed ground marker (markers.csv).
struct KnownMarker {
  std::string name;
  bool control = false;
  Eigen::Vector2d utm = Eigen::Vector2d::Zero();
  double size_m = 1.0;
};

/// markers.csv as fleetmap capture writes it; empty when there is none.
std::vector<KnownMarker> ReadMarkers(const std::filesystem::path& path);

/// Where a marker was found in the mosaic.
struct MarkerCheck {
  KnownMarker marker;
  bool found = false;
  Eigen::Vector2d error_m = Eigen::Vector2d::Zero();  ///< found - surveyed (east, north)
  double score = 0.0;  ///< normalised cross-correlation of the template
};

struct ErrorStats {
  int count = 0;
  double mean = 0, rms = 0, p95 = 0, max = 0;
};

/// How good the map is.
struct MosaicQuality {
  std::vector<MarkerCheck> markers;
  ErrorStats checkpoints_m;   ///< absolute: checkpoint markers, metres
  ErrorStats control_m;       ///< the control markers, metres
  ErrorStats seams_px;        ///< relative: misalignment across seams, output pixels
  /// ... across the seams between two photos of one group: what the bundle
  /// adjustment achieved, without the groups placed by their geotags alone.
  ErrorStats seams_within_groups_px;
  /// The seam samples taken, of which seams_px.count were measured: the
  /// others' two views do not correlate (plain ground, or a tree or a roof
  /// that the two photos see from two sides).
  int seam_samples = 0;
};

/// Finds each marker in the mosaic (template matching within `search_m`
/// of its surveyed position, then a sub-pixel saddle point) and measures
/// gathers the misalignment across the seams that composing measured
/// (phase correlation of the two photos' orthorectified patches at each
/// seam sample); `component` is each photo's group.
MosaicQuality MeasureQuality(const std::filesystem::path& mosaic, const OrthoResult& ortho,
                             const std::vector<int>& component,
                             const std::vector<KnownMarker>& markers, double search_m);

ErrorStats Stats(std::vector<double> values);

}  // namespace fleetmap::imaging
