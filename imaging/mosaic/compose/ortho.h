#pragma once
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "imaging/mosaic/bundle/bundle_adjust.h"
#include "imaging/mosaic/bundle/ground_surface.h"
#include "imaging/mosaic/compose/vignetting.h"
#include "imaging/imaging_options.h"
#include "imaging/mosaic/photo_set.h"
#include "mission/polygon.h"
#include "core/progress.h"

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
struct PhotoGain {
  cv::Vec3d level = cv::Vec3d(1, 1, 1), across = cv::Vec3d(0, 0, 0), down = cv::Vec3d(0, 0, 0);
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
  double compose_time_s = 0.0;
  double cog_time_s = 0.0;
};

/// Decoded photos, kept up to a memory budget (least recently used first
/// out): full size in colour, or with `gray_width_px`, in grayscale reduced
/// by the JPEG decoder to at most that width (ReducedGrayFlag).
/// Thread-safe; a photo in use stays alive after eviction.
class PhotoCache {
 public:
  PhotoCache(const PhotoSet& set, double budget_mb, int gray_width_px = 0);
  /// The photo, decoded on first use; an empty image when it cannot be
  /// decoded (the map then leaves its ground to the other photos).
  std::shared_ptr<const cv::Mat> Get(int photo);
  /// The photos Get could not decode, ascending.
  std::vector<int> undecodable() const;
  /// Tells the cache in which steps each photo is needed (`steps[i]`,
  /// ascending; empty: never). From then on, Advance(step) drops the photos
  /// that no later step needs, and a full cache drops the photo needed
  /// latest (Belady's rule) instead of the least recently used.
  void Schedule(std::vector<std::vector<int>> steps);
  void Advance(int step);
  /// Back to least recently used.
  void ClearSchedule();
  double decode_time_s() const { return decode_time_s_; }
  int decodes() const { return decodes_; }
  long long peak_bytes() const { return peak_bytes_; }

 private:
  const PhotoSet& set_;
  int gray_width_px_;
  long long budget_, bytes_ = 0, peak_bytes_ = 0;
  std::vector<std::shared_ptr<const cv::Mat>> images_;
  std::vector<long long> last_use_;
  long long clock_ = 0;
  std::vector<std::vector<int>> steps_;  // empty: no schedule
  int NextUse(size_t photo) const;
  int step_ = 0;
  void Drop(int photo);
  double decode_time_s_ = 0.0;
  int decodes_ = 0;
  std::vector<bool> undecodable_;
  mutable std::mutex mutex_;
};

/// Per-photo gains that make overlapping photos agree in brightness and
/// colour: least squares over samples of the pairs' overlaps (after the
/// vignetting), the level pulled towards 1 and the tilts towards 0.
std::vector<PhotoGain> ExposureGains(const PhotoSet& set, const BundleResult& b,
                                     const std::vector<PhotoPair>& pairs,
                                     const std::vector<Vignetting>& vignetting);

/// Projects every registered photo onto the ground (the plane of `b`, or
/// `ground` when given) at the output GSD
/// (`options.gsd_m`, or the photos' median GSD), choosing for each ground
/// pixel the photo whose nadir is nearest (a Voronoi seam) and feathering
/// across seams over `options.feather_m`, with exposure compensation;
/// composes block by block into a temporary tiled GeoTIFF and converts it
/// to a Cloud Optimized GeoTIFF (RGBA, alpha = data, EPSG of `epsg`,
/// overviews, `options.compress`). `clip` bounds the canvas; coverage is
/// measured over `area` when given. Throws fleetmap::Error (exit 3) naming
/// the file when GDAL cannot write it.
OrthoResult WriteOrthomosaic(const PhotoSet& set, const BundleResult& b,
                             const GroundSurface* ground, const std::vector<PhotoPair>& pairs, const MosaicOptions& options,
                             PhotoCache& cache,
                             const std::optional<mission::Box>& clip,
                             const std::vector<mission::Polygon>& area, int epsg,
                             const std::filesystem::path& path, const ProgressFn& progress = {});

}  // namespace fleetmap::imaging
