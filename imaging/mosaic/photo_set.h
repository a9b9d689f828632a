#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mission/camera.h"
#include "mission/geo_frame.h"

namespace fleetmap::imaging {

/// One usable input photo: where the geotag says it was taken (in the
/// photo set's UTM frame) and the camera's intrinsics.
struct Photo {
  std::filesystem::path path;
  std::string name;            ///< file name
  int width_px = 0;
  int height_px = 0;
  double focal_px = 0.0;       ///< initial focal length (x), pixels
  double aspect = 1.0;         ///< fy / fx (1 for square pixels)
  std::string camera_key;      ///< photos with the same key share intrinsics
  Eigen::Vector3d gps = Eigen::Vector3d::Zero();  ///< easting, northing, altitude (m)
  bool has_altitude = true;    ///< false: gps.z() is not known (no GPSAltitude)
  bool has_heading = false;
  double heading_deg = 0.0;    ///< geotag heading, clockwise from north
  /// The camera's tilt from the drone's own sensors (DJI XMP gimbal
  /// angles): pitch -90 is straight down.
  bool has_attitude = false;
  double pitch_deg = -90.0;
  double roll_deg = 0.0;
  bool has_relative_altitude = false;
  double relative_altitude_m = 0.0;  ///< above the take-off point (DJI XMP)
  std::string capture_time;    ///< EXIF DateTimeOriginal, "" when none
  double exposure_time_s = 0.0;  ///< EXIF ExposureTime, 0 = unknown
  bool has_speed = false;      ///< the drone's ground speed is known (XMP)
  double speed_mps = 0.0;
  /// The file as it was read: a photo that changes later (still being
  /// copied) would map other pixels than it was matched by.
  std::uintmax_t file_bytes = 0;
  std::int64_t file_time_ns = 0;
  std::string focal_source;    ///< where focal_px came from (photo_intrinsics.h)
  /// The photo in colour, at most kPreviewWidthPx wide: what checking that
  /// it decodes gave, kept for exposure compensation.
  cv::Mat preview;
};

constexpr int kPreviewWidthPx = 160;

/// A ground control point seen in a photo (OpenDroneMap gcp_list.txt).
struct GcpObservation {
  std::string name;
  Eigen::Vector3d world = Eigen::Vector3d::Zero();  ///< in the photo set's UTM frame
  int photo = -1;              ///< index into PhotoSet::photos
  double u_px = 0.0, v_px = 0.0;
};

/// Where a photo says it was taken: from EXIF GPS or geo.txt.
struct Geotag {
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0;
  bool has_heading = false;
  double heading_deg = 0.0;
  bool has_altitude = true;
  /// From EXIF whose hemisphere references are missing or unknown
  /// (PhotoTags::gps_reference_problem), "" otherwise.
  std::string reference_problem;
};

/// What a caller wants of the one decode that proves each photo whole:
/// its reduction (1, 2, 4 or 8) by the photo's width, px (8 when not
/// given), and to see the decode (called from the reading threads, for
/// usable photos only).
struct ProbeHook {
  std::function<int(int width_px)> reduction;
  std::function<void(const std::filesystem::path& path, const cv::Mat& bgr, int reduction)> seen;
};

/// The cv::imread flag of a colour decode reduced 1, 2, 4 or 8 times.
int ReducedColorFlag(int reduction);

/// One image file as a mosaic input: EXIF (exiv2), a reduced decode to prove
/// the data is whole, the geotag (`sidecar` when given, else EXIF GPS) and
/// the intrinsics (EXIF, else `fallback_camera`). nullopt, with `why` saying
/// what is wrong, for a file that is not an image, is truncated, has no
/// geotag or one out of range, or has no plausible focal length. `geotag`,
/// when not null, receives the geotag of a usable photo. Never throws for a
/// bad file (fuzzed by fuzz/fuzz_photo.cc).
/// The image's size is what its data holds, turned by the EXIF
/// Orientation as every decode here turns it; `sensor_width_mm` (0 =
/// none) is the user's figure for a camera EXIF and the table do not
/// describe (photo_intrinsics.h).
std::optional<Photo> ReadPhoto(const std::filesystem::path& path,
                               const std::optional<Geotag>& sidecar,
                               const std::optional<mission::Camera>& fallback_camera,
                               double sensor_width_mm, Geotag* geotag, std::string* why,
                               const ProbeHook* hook = nullptr);

/// cv::imread(path, flags), with an empty Mat where OpenCV would throw
/// (a reduced decode of a PNG or TIFF smaller than the reduction does).
/// Every decode of an input photo goes through here.
cv::Mat DecodeImage(const std::filesystem::path& path, int flags);

/// A photo that is not in the map, and why.
struct PhotoLeftOut {
  std::string photo;   ///< its file name
  std::string reason;  ///< "no GPS position in its EXIF", ...
};

/// The photos a mosaic is made from.
struct PhotoSet {
  mission::GeoFrame frame = mission::GeoFrame::ForZone(30, true);
  std::vector<Photo> photos;
  std::vector<GcpObservation> gcps;
  std::vector<PhotoLeftOut> skipped;  ///< files that are not photos fleetmap can use
  std::vector<std::filesystem::path> image_files;  ///< the folder's image files when read
  std::vector<std::string> warnings;  ///< the skipped files, and bad GCP lines
};

/// Reads every JPEG/TIFF/PNG in `dir`: the geotag from `geo_file`
/// (OpenDroneMap's geo.txt, geo_file.h) when it lists the image, else from
/// EXIF GPS; the
/// intrinsics from EXIF (focal length with the focal-plane resolution or
/// the 35 mm equivalent), else from `fallback_camera`. A file that cannot be
/// decoded, has no geotag or no usable focal length is skipped with a
/// warning naming it. `gcp_file` (OpenDroneMap format), when it exists, adds
/// ground control. Throws fleetmap::Error (exit 2) naming `dir` when fewer
/// than two photos are usable.
PhotoSet LoadPhotoSet(const std::filesystem::path& dir,
                      const std::optional<mission::Camera>& fallback_camera,
                      double sensor_width_mm, const std::filesystem::path& gcp_file,
                      const std::filesystem::path& geo_file = {},
                      const ProbeHook* hook = nullptr);

/// Throws fleetmap::Error (exit 2) when a photo of `set` is not as it was
/// read (its size or time changed, or it is gone), or the folder `dir`
/// holds image files it did not when it was read: photos still being
/// copied gave a map with a grey third and "79 of 79 registered". The
/// message names the photos.
void RequireUnchangedSince(const PhotoSet& set, const std::filesystem::path& dir);

/// The photos of `set` in the order they were taken: EXIF time, then name.
std::vector<int> CaptureOrder(const PhotoSet& set);

}  // namespace fleetmap::imaging
