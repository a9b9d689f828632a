#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "imaging/camera_model.h"
#include "imaging/capture/ground_truth.h"
#include "imaging/imaging_options.h"
#include "mission/camera.h"
#include "mission/geo_frame.h"
#include "core/progress.h"

namespace fleetmap::imaging {

/// One camera trigger: the true 6-DOF pose (for rendering and evaluation)
/// and what the GPS and IMU measured (for the tags). Heights are above the
/// take-off ground; angles are roll, pitch, yaw (ZYX, rad, ENU world, FLU
/// body).
struct Shot {
  std::string vehicle;
  int index = 0;
  double t_s = 0.0;
  mission::Camera camera;
  mission::Utm true_utm{0, 0};
  double true_height_m = 0.0;
  Eigen::Vector3d true_rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d true_velocity = Eigen::Vector3d::Zero();  ///< ENU, m/s
  mission::Utm measured_utm{0, 0};
  double measured_height_m = 0.0;
  Eigen::Vector3d measured_rpy = Eigen::Vector3d::Zero();
};

/// The photo `shot` would give: rendered from the true pose by casting
/// every pixel's (distorted) ray onto the ground and sampling the truth at
/// the pixel's footprint, then the camera's effects. Deterministic for
/// (shot, seed).
cv::Mat RenderShot(const GroundTruth& truth, const CameraModel& model, const Shot& shot,
                   const CaptureOptions& options, std::uint64_t seed);

/// What a capture run rendered.
struct CaptureReport {
  int photos = 0;
  double render_time_s = 0.0;  ///< wall time of rendering and encoding
  double truth_time_s = 0.0;   ///< wall time of truth.tif
  double mean_gsd_m = 0.0;
  long long bytes = 0;         ///< of the JPEGs
  int gcp_observations = 0;    ///< lines of gcp_list.txt
  std::vector<std::string> warnings;
};

/// The file name of a shot's photo: <vehicle>_<nnn>.jpg, from 001.
std::string PhotoName(const Shot& shot);

/// The camera's pose at the shot, as flown (not as measured).
CameraPose TruePose(const Shot& shot);
/// The ground sampling distance of the shot at the image centre, m.
double ShotGsdM(const Shot& shot);
/// One camera model per distinct camera of `shots`, by camera name.
std::map<std::string, std::unique_ptr<CameraModel>> CameraModels(const std::vector<Shot>& shots,
                                                                 const CaptureOptions& options);

/// Renders every shot in parallel into `dir` as JPEG with EXIF GPS (the
/// measured position, altitude above sea level = `ground_elevation_m` +
/// measured height): the photos only (capture_files.h writes what goes
/// beside them).
CaptureReport WritePhotos(const GroundTruth& truth, const std::vector<Shot>& shots,
                          const CaptureOptions& options, const mission::GeoFrame& frame,
                          double ground_elevation_m, std::uint64_t seed,
                          const std::filesystem::path& dir, const ProgressFn& progress = {});

}  // namespace fleetmap::imaging
