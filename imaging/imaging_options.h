#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/option_schema.h"

namespace fleetmap::imaging {

/// Options of the synthetic photos (YAML section `imaging`); the ranges and
/// meanings are in Schema().
struct CaptureOptions {
  // Ground truth.
  /// Ground-truth raster resolution, m; nullopt (`auto`): half the finest
  /// GSD the fleet's photos have, which is all the raster can show of them.
  std::optional<double> truth_gsd_m;
  bool write_truth = true;       ///< write OUT/truth/truth.tif
  double row_spacing_m = 2.5;    ///< vine row spacing
  double row_angle_deg = 0.0;    ///< row direction, clockwise from north
  double track_width_m = 3.0;    ///< headland track inside the boundary
  int markers = 16;              ///< ground markers (GCPs and checkpoints)
  double marker_size_m = 1.0;    ///< side of a marker
  // Camera.
  double distortion_k1 = -0.03;  ///< radial distortion, x_d = x (1 + k1 r^2 + k2 r^4)
  double distortion_k2 = 0.005;
  double vignetting = 0.25;      ///< brightness lost at the image corners
  double exposure_sigma = 0.05;  ///< shot-to-shot exposure variation (log, 1 sigma)
  double white_balance_sigma = 0.02;  ///< per-channel gain variation (log, 1 sigma)
  double noise_sigma_dn = 1.5;   ///< read noise, digital numbers (of 255)
  double shot_noise = 0.3;       ///< photon noise: sigma = shot_noise * sqrt(DN)
  double exposure_time_s = 0.002;  ///< shutter time, for motion blur
  int jpeg_quality = 90;
  int threads = 0;               ///< 0 = every core

  /// The options' table: keys, ranges, defaults, meanings.
  static const OptionSchema<CaptureOptions>& Schema();
  /// Every option in its range (Schema); the reason in `*why` otherwise.
  bool IsValid(std::string* why) const;
};

/// The feature detectors the mosaic can match with.
enum class FeatureDetector { kOrb, kSift, kAkaze };
inline const std::vector<std::string>& FeatureDetectorNames() {
  static const std::vector<std::string> names = {"orb", "sift", "akaze"};
  return names;
}

/// How the photos' brightness is made to agree (exposure.h): a level per
/// channel and a tilt across each photo, or a level and a smooth gain field.
enum class GainModel { kTilt, kField };
inline const std::vector<std::string>& GainModelNames() {
  static const std::vector<std::string> names = {"tilt", "field"};
  return names;
}

/// Which photo draws each part of the map (seam_finder.h): the one whose
/// nadir is nearest, or the labelling a graph cut finds.
enum class SeamModel { kNadir, kGraphCut };
inline const std::vector<std::string>& SeamModelNames() {
  static const std::vector<std::string> names = {"nadir", "graphcut"};
  return names;
}

/// How the photos are blended across the seams (blender.h): linearly over
/// the feather, or the low frequencies over a wide band besides.
enum class BlendModel { kFeather, kTwoBand };
inline const std::vector<std::string>& BlendModelNames() {
  static const std::vector<std::string> names = {"feather", "twoband"};
  return names;
}

/// What the map is orthorectified onto: "auto" (the surface fitted to the
/// tie points when it reprojects them better than the plane), "plane" (the
/// bundle's) or "surface".
enum class GroundChoice { kAuto, kPlane, kSurface };
inline const std::vector<std::string>& GroundChoiceNames() {
  static const std::vector<std::string> names = {"auto", "plane", "surface"};
  return names;
}

/// The maps' lossless compression.
enum class Compression { kZstd, kDeflate, kLzw, kNone };
inline const std::vector<std::string>& CompressionNames() {
  static const std::vector<std::string> names = {"ZSTD", "DEFLATE", "LZW", "NONE"};
  return names;
}

/// Which band of the photos is which, as stored in the map's first three
/// bands: RGB, a consumer camera; NGB, a camera converted to near-infrared
/// in its red channel behind a blue filter (green and blue kept); RGN,
/// near-infrared in the third band; NRG, colour-infrared (near-infrared,
/// red, green).
enum class BandOrder { kRgb, kNgb, kRgn, kNrg };
inline const std::vector<std::string>& BandOrderNames() {
  static const std::vector<std::string> names = {"RGB", "NGB", "RGN", "NRG"};
  return names;
}

/// A choice's name, as the options' schema spells it.
template <class E>
const std::string& NameOf(E value, const std::vector<std::string>& names) {
  return names.at(static_cast<size_t>(value));
}

/// The narrowest sensor of any camera, mm (phone cameras are about 4 mm).
inline constexpr double kMinSensorWidthMm = 0.5;

/// Options of the orthomosaic (YAML section `mosaic`); the ranges and
/// meanings are in Schema().
struct MosaicOptions {
  std::optional<double> gsd_m;  ///< output resolution; nullopt (`auto`): the photos' median GSD
  int neighbours = 8;          ///< k nearest geotags to match each photo with
  FeatureDetector features = FeatureDetector::kOrb;
  int max_features = 6000;
  int guided_features = 2000;  ///< per photo, matched in every pair
  int anchor_features = 800;   ///< per photo, for the coarse stage of matching
  int pyramid_levels = 3;      ///< ORB's scale levels (1.2 apart); 8 when the block splits
  int feature_width_px = 2100; ///< detect on photos reduced to at most this width
  double ratio = 0.8;          ///< Lowe's ratio test
  double ransac_px = 3.0;      ///< RANSAC threshold, full-resolution pixels
  int min_inliers = 25;        ///< fewer and a pair is dropped
  double gps_sigma_m = 2.0;    ///< horizontal accuracy of the geotags, 1 sigma
  double gps_vertical_sigma_m = 3.0;
  double geotag_tolerance_sigma = 3.0;  ///< pairs that disagree more are rejected
  bool use_gcps = true;        ///< use gcp_list.txt when there is one
  double feather_m = 1.0;      ///< width of the blend across a seam, m
  /// Tie points measured along the map's seams, every so many metres
  /// (seam_ties.h); 0: none.
  double seam_tie_step_m = 1.5;
  bool exposure_compensation = true;
  GainModel exposure_model = GainModel::kField;
  SeamModel seams = SeamModel::kGraphCut;
  BlendModel blend = BlendModel::kTwoBand;
  bool vignetting_correction = true;  ///< fit each camera's vignetting over the overlaps, remove it
  int block_px = 512;          ///< output block (and COG tile) size
  double cache_mb = 1024;      ///< decoded photos kept in memory
  GroundChoice ground = GroundChoice::kAuto;
  Compression compress = Compression::kZstd;
  int max_iterations = 50;     ///< bundle adjustment
  /// Sensor width for photos whose EXIF has a focal length in mm but no
  /// sensor size, of a camera not in the built-in table; 0 = none.
  double sensor_width_mm = 0.0;
  BandOrder band_order = BandOrder::kRgb;
  /// The vegetation index's resolution, m (0 = the map's).
  double vegetation_gsd_m = 0.1;

  /// The options' table: keys, ranges, defaults, meanings.
  static const OptionSchema<MosaicOptions>& Schema();
  /// Every option in its range (Schema), and the options agree with each
  /// other; the reason in `*why` otherwise.
  bool IsValid(std::string* why) const;
};

}  // namespace fleetmap::imaging
