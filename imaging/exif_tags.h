#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fleetmap::imaging {

/// What a photo's EXIF says about where and how it was taken.
struct PhotoTags {
  std::string make;
  std::string model;
  double focal_length_mm = 0.0;
  double focal_length_35mm = 0.0;   ///< 35 mm equivalent, 0 = unknown
  double sensor_width_mm = 0.0;     ///< from the focal-plane resolution, 0 = unknown
  double sensor_height_mm = 0.0;
  /// EXIF's PixelX/YDimension when given, else the data's: the size the
  /// focal-plane resolution refers to, which is the camera's, not always
  /// the file's (a resized photo keeps the camera's figures).
  int width_px = 0;
  int height_px = 0;
  int data_width_px = 0;            ///< the image data's own size (its header), 0 = unknown
  int data_height_px = 0;
  int orientation = 1;              ///< EXIF Orientation, 1..8 (5..8 swap width and height)
  std::string date_time;            ///< "YYYY:MM:DD HH:MM:SS"
  std::string description;
  bool has_gps = false;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  bool has_altitude = false;        ///< GPSAltitude present (has_gps may hold without it)
  double alt_m = 0.0;               ///< above sea level (GPSAltitudeRef 1: below)
  bool has_heading = false;
  double heading_deg = 0.0;         ///< image direction, clockwise from true north
  /// Why the geotag's hemisphere is a guess, "" when it is not: a missing
  /// or unknown GPSLatitudeRef (N/S) or GPSLongitudeRef (E/W), read as
  /// north or east.
  std::string gps_reference_problem;
  // DJI's XMP (namespace drone-dji): what the drone's own sensors said.
  bool has_relative_altitude = false;
  double relative_altitude_m = 0.0;  ///< above the take-off point
  bool has_gimbal = false;
  double gimbal_yaw_deg = 0.0;       ///< clockwise from north
  double gimbal_pitch_deg = -90.0;   ///< -90 = straight down
  double gimbal_roll_deg = 0.0;
  bool has_flight_yaw = false;
  double flight_yaw_deg = 0.0;       ///< the aircraft's heading, clockwise from north
  double exposure_time_s = 0.0;      ///< EXIF ExposureTime, 0 = unknown
  /// The aircraft's ground speed as the photo was taken (DJI XMP
  /// FlightX/Y/ZSpeed, senseFly XMP GroundSpeed), m/s.
  bool has_speed = false;
  double speed_mps = 0.0;
};

/// senseFly's XMP namespace (eBee): its Height is above the take-off point.
inline constexpr const char* kSenseflyXmpNamespace = "http://ns.sensefly.com/sensefly/1.0/";

/// DJI's XMP namespace, as DJI drones write it.
inline constexpr const char* kDjiXmpNamespace = "http://www.dji.com/drone-dji/1.0/";

/// `jpeg` with the tags written into its EXIF block (exiv2). Throws
/// fleetmap::Error when exiv2 refuses the image.
std::vector<unsigned char> WithExif(const std::vector<unsigned char>& jpeg,
                                    const PhotoTags& tags);

/// The tags of an image file, or nullopt with `why` set when the file is
/// not an image exiv2 can read. Missing tags stay at their defaults
/// (has_gps false when there is no complete GPS position).
std::optional<PhotoTags> ReadPhotoTags(const std::filesystem::path& path, std::string* why);

}  // namespace fleetmap::imaging
