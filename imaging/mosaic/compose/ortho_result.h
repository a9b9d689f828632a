#pragma once
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "imaging/mosaic/compose/seam_visibility.h"
#include "imaging/mosaic/compose/vignetting.h"

namespace fleetmap::imaging {

/// A ground point on a seam and the two photos that meet there.
struct SeamSample {
  Eigen::Vector2d ground = Eigen::Vector2d::Zero();
  int a = -1, b = -1;
  /// Misalignment of the two photos' views there (SeamShiftPx), measured
  /// while composing, when both photos are at hand; -1: not measured.
  double shift_px = -1.0;
};

/// A photo's brightness correction, per channel (B, G, R): the gain at
/// pixel (u, v) is `level` + `across` x (u - cx) / width + `down` x
/// (v - cy) / height, a plane over the photo: the exposure, and the
/// brightness that the sun's angle and the ground's sheen tilt across it.
/// Times `field` where there is one: a luminance gain on a lattice of nodes
/// over the photo (row 0 and column 0 on its top-left corner, the last on
/// its bottom-right), bilinear between them, the same in every channel so
/// that band ratios keep their values: brightness that varies inside the
/// photo, as the sun's hotspot round the aircraft's shadow.
struct PhotoGain {
  cv::Vec3d level = cv::Vec3d(1, 1, 1), across = cv::Vec3d(0, 0, 0), down = cv::Vec3d(0, 0, 0);
  cv::Mat1f field;
};

/// What the seam finder (seam_finder.h) chose, for the log and quality.json.
struct SeamStats {
  std::string model;              ///< SeamModelNames
  long long nodes = 0;            ///< lattice nodes that some photo sees
  long long moved_nodes = 0;      ///< of those, drawn by another photo than the nearest nadir's
  double energy_nadir = 0, energy = 0;  ///< the cost of the nearest-nadir seams, and of the chosen
  double time_s = 0;
};

/// What the orthorectification produced.
struct OrthoResult {
  int width_px = 0, height_px = 0;
  double gsd_m = 0.0;
  double origin_x = 0.0, origin_y = 0.0;  ///< top-left corner, UTM
  int photos_used = 0;             ///< registered photos that compose part of the map
  /// Registered photos that compose none of it: every part of their ground
  /// is composed from nearer photos, or from the block's when they are not
  /// in it.
  std::vector<int> photos_hidden;
  double coverage_pct = 0.0;       ///< of `area` (or of the canvas) that has data
  std::vector<SeamSample> seams;
  std::vector<PhotoGain> gains;    ///< exposure compensation per photo
  std::vector<Vignetting> vignetting;  ///< removed, per camera (BundleResult::intrinsics)
  /// Mean brightness step (of 255) between the two photos on the seam
  /// lines, after the corrections: what shows as a photo's outline.
  double seam_step_dn = 0.0;
  /// How visible the seams are against the field's own texture.
  SeamVisibility seam_visibility;
  SeamStats seam_finder;
  double compose_time_s = 0.0;
  double cog_time_s = 0.0;
};

}  // namespace fleetmap::imaging
