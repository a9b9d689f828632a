#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "imaging/imaging_options.h"
#include "imaging/mosaic/features/matching.h"
#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// A photo's adjusted pose.
struct CameraEstimate {
  Eigen::Vector3d angle_axis = Eigen::Vector3d::Zero();  ///< world -> camera
  Eigen::Vector3d center = Eigen::Vector3d::Zero();      ///< UTM easting, northing, altitude
  int intrinsics = 0;       ///< index into BundleResult::intrinsics
  bool registered = false;  ///< tied to the others by enough observations
  bool left_out = false;    ///< of the climb, the descent, or oblique: never in the block
  int observations = 0;
  /// The altitude the adjustment's prior pulls towards: the geotag's, less
  /// its drift when the altitudes drift.
  double altitude_prior_m = 0.0;
};

/// Intrinsics shared by the photos of one camera.
struct Intrinsics {
  std::string key;
  double f = 0, k1 = 0, k2 = 0;  ///< refined
  double aspect = 1, cx = 0, cy = 0;
  int width = 0, height = 0;
};

/// A tie point of the adjusted block: its ground point and where each
/// registered photo that saw it sees it (full-size pixels).
struct TiePoint {
  Eigen::Vector2d xy;
  double z_m = 0.0;  ///< its altitude as adjusted: the plane's, or its own
  std::vector<std::pair<int, Eigen::Vector2d>> seen;  ///< (photo, pixel)
};

/// The adjusted block and how well it holds together.
struct BundleResult {
  std::vector<CameraEstimate> cameras;
  std::vector<Intrinsics> intrinsics;
  double ground_z_m = 0.0;            ///< the ground plane's altitude
  int pairs_matched = 0;
  int pairs_refitted = 0;             ///< disagreed with the geotags, fitted again
  int pairs_rejected_geotag = 0;      ///< still disagreed: dropped
  int pairs_rejected_loops = 0;       ///< broke more loops of three than they closed
  int pairs_rejected_bundle = 0;      ///< the adjusted block disagreed with them
  int pairs_used = 0;
  int tracks = 0;
  int observations = 0;
  int registered = 0;
  int components = 0;                 ///< connected groups of matched photos
  std::vector<int> component;         ///< each photo's group (one photo's index in it)
  int largest_group = -1;             ///< the largest group's entry in `component`
  int largest_component = 0;
  double reprojection_rms_px = 0.0;
  /// The reprojection error per degree of freedom (the squared errors'
  /// sum over twice the observations less the tie points' unknowns).
  double reprojection_sigma_px = 0.0;
  /// The tie points each at its own height (true) or on the plane, and
  /// each model's error per degree of freedom (FreeTheHeights in
  /// bundle_adjust.cc).
  bool free_heights = false;
  double plane_sigma_px = 0.0, free_heights_sigma_px = 0.0;
  double gps_residual_rms_m = 0.0;    ///< horizontal, adjusted centre - geotag
  double gps_vertical_rms_m = 0.0;
  /// How far the geotags' altitudes drift against the image scale over the
  /// flight, m (a consumer GPS: tens of metres).
  double altitude_drift_m = 0.0;
  int left_out = 0;                   ///< photos left out: climb, descent, oblique
  /// Every usable photo the block does not hold: left out, or tied to too
  /// few others.
  std::vector<PhotoLeftOut> not_mapped;
  int gcp_observations = 0;
  double gcp_rms_px = 0.0;
  int iterations = 0;
  std::vector<TiePoint> tie_points;   ///< seen by two or more registered photos
  std::vector<std::string> warnings;
};

/// Initial poses from the geotags (position; heading from the tags or, when
/// they have none, from the pairs' image motion against the GPS baselines;
/// the ground height from the pairs' image scale), rejection of pairs that
/// disagree with the geotags by more than their accuracy, tracks, then a
/// Ceres bundle adjustment: 6-DOF cameras, ground points on a common ground
/// plane, per-camera focal length and radial distortion, GPS priors weighted
/// by their accuracy, GCP residuals, a Huber loss, sparse Schur solver,
/// and a second pass without the outliers of the first.
/// Photos taken far from the survey's height (the climb after take-off,
/// the descent) or obliquely are left out, with a warning naming each, and
/// altitudes that drift are corrected, unless `survey_photos_only`
/// (fleetmap's own capture, whose altitudes are as measured).
BundleResult AdjustBundle(const PhotoSet& set, const std::vector<PhotoFeatures>& features,
                          std::vector<PhotoPair> pairs, const MosaicOptions& options,
                          bool survey_photos_only = false);

/// The block adjusted once more over all of `b->tie_points`, which may hold
/// points that no feature gave (the seam tie points, AddSeamTiePoints),
/// from the poses as they are: each point at its own height when
/// `b->free_heights`, else on the plane; the same priors and the same two
/// passes as AdjustBundle's. The tie points' positions, the poses and the
/// intrinsics are updated; which photos are registered, and the figures
/// AdjustBundle reported, stay as they were. Returns the observations'
/// reprojection RMS, px.
double AdjustOverTiePoints(const PhotoSet& set, const MosaicOptions& options, BundleResult* b);

/// Pixel (u, v) of camera `c` that sees ground point (x, y, ground_z);
/// false behind the camera.
bool ProjectGround(const BundleResult& b, int c, double x, double y, double* u, double* v);

/// Pixel (u, v) of camera `c` that sees `world` (UTM x, y and altitude);
/// false behind the camera.
bool ProjectPoint(const BundleResult& b, int c, const Eigen::Vector3d& world, double* u,
                  double* v);

/// Where camera `c` sees `world`, px; `*ok` false behind the camera (the
/// pixel is then meaningless).
cv::Point2d ProjectPixel(const BundleResult& b, int c, const Eigen::Vector3d& world, bool* ok);

/// Ground point (on z = ground_z) that pixel (u, v) of camera `c` sees.
Eigen::Vector2d BackProject(const BundleResult& b, int camera, double u, double v);

}  // namespace fleetmap::imaging
