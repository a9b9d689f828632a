#include "imaging/capture/capture.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "imaging/exif_tags.h"
#include "imaging/capture/photo_effects.h"
#include "imaging/photo_intrinsics.h"
#include "core/output_files.h"
#include "core/safe_name.h"
#include "core/text_format.h"

namespace fleetmap::imaging {
namespace {

// FNV-1a: a seed per shot that does not depend on the standard library.
std::uint64_t ShotSeed(std::uint64_t seed, const std::string& vehicle, int index) {
  std::uint64_t h = 1469598103934665603ull ^ seed;
  auto mix = [&](unsigned char c) {
    h ^= c;
    h *= 1099511628211ull;
  };
  for (unsigned char c : vehicle) mix(c);
  for (int i = 0; i < 4; ++i) mix(static_cast<unsigned char>(index >> (8 * i)));
  return h;
}

// The nominal day of every flight, for EXIF dates: the paper's field
// campaign season; time of day from the shot time.
std::string DateTime(double t_s) {
  const long s = 10 * 3600 + static_cast<long>(std::floor(t_s));
  char buf[32];
  std::snprintf(buf, sizeof buf, "2011:06:15 %02ld:%02ld:%02ld", (s / 3600) % 24, (s / 60) % 60,
                s % 60);
  return buf;
}

}  // namespace

CameraPose TruePose(const Shot& shot) {
  return NadirCameraPose(Eigen::Vector3d(shot.true_utm.x(), shot.true_utm.y(), shot.true_height_m),
                         shot.true_rpy);
}

double ShotGsdM(const Shot& shot) { return shot.true_height_m / shot.camera.FocalPx(); }

std::map<std::string, std::unique_ptr<CameraModel>> CameraModels(const std::vector<Shot>& shots,
                                                                 const CaptureOptions& options) {
  std::map<std::string, std::unique_ptr<CameraModel>> models;
  for (const Shot& s : shots) {
    auto& m = models[s.camera.name];
    if (!m) m = std::make_unique<CameraModel>(s.camera, options.distortion_k1, options.distortion_k2);
  }
  return models;
}

std::string PhotoName(const Shot& shot) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%03d.jpg", shot.index + 1);
  return shot.vehicle + buf;
}

cv::Mat RenderShot(const GroundTruth& truth, const CameraModel& model, const Shot& shot,
                   const CaptureOptions& options, std::uint64_t seed) {
  const CameraPose pose = TruePose(shot);
  cv::Mat world, image;
  model.GroundPoints(pose, truth.origin(), &world);
  const double footprint = std::max(shot.true_height_m, 0.1) / model.fx();
  truth.Sample(world, footprint, &image);
  // Image motion during the exposure (translation only).
  const Eigen::Vector3d v_cam = pose.world_from_camera.transpose() * shot.true_velocity;
  const double range = std::max(shot.true_height_m, 0.1);
  const cv::Vec2d blur(model.fx() * v_cam.x() / range * options.exposure_time_s,
                       model.fy() * v_cam.y() / range * options.exposure_time_s);
  ApplyCameraEffects(options, DrawVariation(options, ShotSeed(seed, shot.vehicle, shot.index)),
                     blur, &image);
  return image;
}

CaptureReport WritePhotos(const GroundTruth& truth, const std::vector<Shot>& shots,
                          const CaptureOptions& options, const mission::GeoFrame& frame,
                          double ground_elevation_m, std::uint64_t seed,
                          const std::filesystem::path& dir, const ProgressFn& progress) {
  RequireValid(options, ErrorSource::kCapture);
  std::atomic<long long> rendered{0};
  CaptureReport report;
  const auto t0 = std::chrono::steady_clock::now();
  const auto models = CameraModels(shots, options);  // the rays are computed once per camera
  std::vector<long long> sizes(shots.size(), 0);
  std::exception_ptr failure;
  std::mutex failure_mutex;
  cv::parallel_for_(
      cv::Range(0, static_cast<int>(shots.size())),
      [&](const cv::Range& range) {
        for (int i = range.start; i < range.end; ++i) {
          try {
            const Shot& s = shots[i];
            const CameraModel& model = *models.at(s.camera.name);
            const cv::Mat image = RenderShot(truth, model, s, options, seed);
            std::vector<unsigned char> jpeg;
            cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality});
            PhotoTags tags = CameraTags(s.camera);
            tags.date_time = DateTime(s.t_s);
            tags.description = "fleetmap synthetic photo " + s.vehicle + " #" +
                               std::to_string(s.index + 1);
            const mission::LatLon ll = frame.ToLatLon(s.measured_utm);
            tags.has_gps = true;
            tags.has_altitude = true;
            tags.lat_deg = ll.lat_deg;
            tags.lon_deg = ll.lon_deg;
            tags.alt_m = ground_elevation_m + s.measured_height_m;
            tags.has_heading = true;
            tags.heading_deg = AircraftAnglesDeg(s.measured_rpy).x();
            const std::vector<unsigned char> tagged = WithExif(jpeg, tags);
            WriteFileAtomic(OutputPath(dir, PhotoName(s)), std::string(tagged.begin(), tagged.end()));
            sizes[i] = static_cast<long long>(tagged.size());
            if (progress) progress(++rendered, static_cast<long long>(shots.size()));
          } catch (...) {
            std::lock_guard<std::mutex> lock(failure_mutex);
            if (!failure) failure = std::current_exception();
          }
        }
      },
      static_cast<double>(shots.size()));
  if (failure) std::rethrow_exception(failure);
  report.render_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.photos = static_cast<int>(shots.size());
  for (long long b : sizes) report.bytes += b;

  for (const Shot& shot : shots) report.mean_gsd_m += ShotGsdM(shot);
  if (!shots.empty()) report.mean_gsd_m /= static_cast<double>(shots.size());
  return report;
}

}  // namespace fleetmap::imaging
