#pragma once
#include <string>

namespace fleetmap::imaging {

/// Options of the synthetic photos (YAML section `imaging`).
struct CaptureOptions {
  // Ground truth.
  /// Ground-truth raster resolution, m; 0 (`auto`): half the finest GSD
  /// the fleet's photos have, which is all the raster can show of them.
  double truth_gsd_m = 0.0;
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

  bool IsValid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (!(truth_gsd_m >= 0)) return fail("truth_gsd_m must be > 0 or auto");
    if (!(row_spacing_m > 0)) return fail("row_spacing_m must be > 0");
    if (jpeg_quality < 1 || jpeg_quality > 100) {
      return fail("jpeg_quality must be in 1..100");
    }
    if (!(vignetting >= 0 && vignetting < 1)) return fail("vignetting must be in [0, 1)");
    return true;
  }
};

/// Options of the orthomosaic (YAML section `mosaic`).
struct MosaicOptions {
  double gsd_m = 0.0;          ///< output resolution; 0 = the photos' median GSD
  int neighbours = 8;          ///< k nearest geotags to match each photo with
  std::string features = "orb";  ///< orb, sift or akaze
  /// Features detected per photo. The strongest `guided_features` of each
  /// are matched first; the rest only in pairs with fewer than 100 inliers
  /// among those: on Seneca's bare soil 2 000 a photo left the block in 12
  /// groups (152 of 167 photos in the largest), 6 000 in 5 (161).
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
  bool exposure_compensation = true;
  bool vignetting_correction = true;  ///< fit each camera's vignetting over the overlaps, remove it
  int block_px = 512;          ///< output block (and COG tile) size
  /// Tie points measured along the map's seams, every so many metres
  /// (seam_ties.h); 0: none.
  double seam_tie_step_m = 1.5;
  double cache_mb = 1024;      ///< decoded photos kept in memory
  /// COG compression: ZSTD, DEFLATE, LZW or NONE. ZSTD by measurement: on
  /// Seneca's 20 736 x 21 648 px map the COG took 8.4 s against DEFLATE's
  /// 11.1 s, for 2 % more bytes (both at level 1 with the predictor).
  std::string compress = "ZSTD";
  /// Which band is which (vegetation_index.h): RGB, NGB, RGN or NRG.
  std::string band_order = "RGB";
  /// The vegetation index's resolution, m (0 = the map's): an index of
  /// every 2.5 cm pixel is 1.7 times the map's bytes and as slow to write.
  double vegetation_gsd_m = 0.1;
  /// Sensor width for photos whose EXIF has a focal length in mm but no
  /// sensor size, of a camera not in the built-in table; 0 = none.
  double sensor_width_mm = 0.0;
  int max_iterations = 50;     ///< bundle adjustment
  /// What the map is orthorectified onto: "auto" (the surface fitted to the
  /// tie points when it reprojects them better than the plane), "plane"
  /// (the bundle's) or "surface".
  std::string ground = "auto";

  bool IsValid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (!(gsd_m >= 0)) return fail("gsd_m must be >= 0");
    if (neighbours < 1) return fail("neighbours must be >= 1");
    if (anchor_features < 50) return fail("anchor_features must be >= 50");
    if (pyramid_levels < 1 || pyramid_levels > 16) return fail("pyramid_levels must be in 1..16");
    if (!(ratio > 0 && ratio < 1)) return fail("ratio must be in (0, 1)");
    if (block_px < 64 || block_px % 16 != 0) return fail("block_px must be a multiple of 16, >= 64");
    return true;
  }
};

}  // namespace fleetmap::imaging
