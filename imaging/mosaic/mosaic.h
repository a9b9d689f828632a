#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "imaging/mosaic/bundle/bundle_adjust.h"
#include "imaging/mosaic/outputs/mosaic_quality.h"
#include "imaging/mosaic/compose/ortho.h"
#include "imaging/mosaic/compose/seam_ties.h"
#include "imaging/mosaic/outputs/vegetation_index.h"
#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// Where the photos are and what is known about them.
struct MosaicInputs {
  std::filesystem::path images;          ///< folder of geotagged photos
  std::filesystem::path gcp_file;        ///< OpenDroneMap gcp_list.txt, optional
  std::filesystem::path geo_file;        ///< OpenDroneMap geo.txt, optional
  std::filesystem::path markers_file;    ///< markers.csv (synthetic runs), optional
  std::optional<mission::Camera> camera; ///< intrinsics when EXIF has none
  /// Every photo was taken on a survey leg (fleetmap's own capture, a
  /// fleet in altitude layers among them): none is left out for its height.
  bool survey_photos_only = false;
  std::optional<mission::Box> clip;      ///< bounds of the canvas
  std::vector<mission::Polygon> area;    ///< coverage is measured over it
};

/// Wall time of each step, seconds.
struct MosaicTiming {
  double load_s = 0, features_s = 0, matching_s = 0, bundle_s = 0, ground_s = 0, compose_s = 0,
         cog_s = 0, vegetation_s = 0, quality_s = 0, total_s = 0;
  double seam_ties_s = 0;       ///< of ground_s: the seam tie points and the block adjusted with them
  double feature_decode_s = 0;  ///< decoding the reduced photos, summed over threads
  double photo_decode_s = 0;    ///< decoding the full photos for the map
  int photo_decodes = 0;
  long long peak_cache_bytes = 0;
  /// The process's peak memory (resident) once each step is done, MB: the
  /// step where it rises is the one that needs it.
  double features_peak_mb = 0, matching_peak_mb = 0, bundle_peak_mb = 0, ground_peak_mb = 0,
         map_peak_mb = 0;
};

/// Everything a mosaic run found out.
struct MosaicReport {
  int photos_input = 0;
  int pairs_candidate = 0;
  std::string features;
  int pyramid_levels = 0;  ///< ORB's, as used
  std::string pyramid_reason;  ///< why those: "the block held together on 3 levels", ...
  /// Why `features` is the detector: "as set", or whether a second one
  /// (AKAZE, when ORB's block held under 90 % of the photos) was kept.
  std::string detector_reason;
  PhotoSet photos;
  BundleResult bundle;
  SurfaceFit ground;       ///< map/dsm.tif beside the map, when fitted
  SeamTies seam_ties;      ///< tie points measured along the seams, for the ground
  OrthoResult ortho;
  VegetationIndex vegetation;  ///< map/vegetation.tif beside the map
  MosaicQuality quality;
  bool has_markers = false;
  double expected_gps_only_m = 0.0;  ///< sigma / sqrt(photos): white-noise bound
  MosaicTiming timing;
  /// Every photo of the folder that is not in the map, and why: skipped
  /// when read, left out of the block, or undecodable at full size.
  std::vector<PhotoLeftOut> not_in_map;
  std::vector<std::string> warnings;
};

/// The scale ratio between two photos that ORB's default 3 pyramid levels
/// (1 to 1.44) still match across, with a margin. A block that comes apart
/// is detected again on 8 levels only when its groups are further apart.
constexpr double kShortPyramidSpan = 1.3;

/// The largest ratio of heights above the ground between the two photos of
/// a candidate pair that the block left in different groups, both
/// registered (a lone photo's height is its geotag's guess); 1 when there
/// is none.
double WidestScaleRatio(const BundleResult& b, const std::vector<std::pair<int, int>>& candidates);

/// Stitches the photos into `map_path` (a Cloud Optimized GeoTIFF) and
/// measures its quality.
/// `matching` and `composing` report progress (pairs, blocks).
MosaicReport BuildMosaic(const MosaicInputs& inputs, const MosaicOptions& options,
                         const std::filesystem::path& map_path, const ProgressFn& matching = {},
                         const ProgressFn& composing = {});

}  // namespace fleetmap::imaging
