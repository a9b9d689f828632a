#pragma once
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "imaging/check/photo_footprint.h"
#include "imaging/check/photo_quality.h"
#include "imaging/check/preview_map.h"
#include "imaging/check/registration.h"
#include "imaging/check/strip_overlap.h"
#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// The photos of one or more folders, each decoded once (in parallel) at
/// its analysis reduction to prove it whole and to look at it, in one UTM frame: `frame` when given
/// (the mission's), else the first folder's. A photo's name is its file
/// name, or folder/file name when several folders are read. Throws
/// fleetmap::Error (exit 2) naming the folder when one holds no usable
/// photo, or when photos of two folders lie in different UTM zones.
struct PhotoFolder {
  std::filesystem::path images;
  std::filesystem::path geo_file;  ///< OpenDroneMap geo.txt, optional
};
/// The photos, and what their one decode (at AnalysisReduction) showed.
struct CheckPhotoSet {
  PhotoSet set;
  std::vector<PhotoLook> looks;  ///< per photo
  std::vector<cv::Mat> views;    ///< per photo, 1/kPreviewGsdFactor of its size, for the preview
  std::vector<PhotoFeatures> features;  ///< per photo, for the quick match
  int reduction = 1;             ///< of the first photo's decode
};
CheckPhotoSet LoadCheckPhotos(const std::vector<PhotoFolder>& folders,
                         const std::optional<mission::GeoFrame>& frame,
                         const std::optional<mission::Camera>& fallback_camera);

/// Where each photo's height above the ground comes from.
struct HeightSource {
  std::vector<double> height_m;  ///< per photo
  std::string how;               ///< "the drones' relative altitudes", ...
};

/// What the photos alone show.
struct PhotoCheck {
  std::vector<std::optional<GroundFootprint>> footprints;
  std::vector<PhotoLook> looks;
  std::vector<PhotoQuality> quality;
  std::vector<Strip> strips;
  std::unique_ptr<PreviewMap> preview;
  double footprints_s = 0.0, preview_s = 0.0;
};

/// The preview map's pixel, in GSDs of the photos.
inline constexpr double kPreviewGsdFactor = 8.0;

/// Footprints at `heights`, looking along each photo's own heading, else
/// the one `registration` found, else its course; the photos judged by
/// their looks, and the preview painted from their views.
PhotoCheck CheckPhotos(const CheckPhotoSet& photos, const Registration& registration,
                       const HeightSource& heights, const QualityLimits& limits);

}  // namespace fleetmap::imaging
