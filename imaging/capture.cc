#include "imaging/capture.h"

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
#include "imaging/photo_effects.h"
#include "imaging/photo_intrinsics.h"
#include "mission/output_files.h"
#include "mission/safe_name.h"
#include "mission/text_format.h"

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

CameraPose TruePose(const Shot& shot) {
  return NadirCameraPose(Eigen::Vector3d(shot.true_utm.x(), shot.true_utm.y(), shot.true_height_m),
                         shot.true_rpy);
}

}  // namespace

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
  std::atomic<long long> rendered{0};
  CaptureReport report;
  const auto t0 = std::chrono::steady_clock::now();
  // One camera model per distinct camera (the rays are computed once).
  std::map<std::string, std::unique_ptr<CameraModel>> models;
  for (const Shot& s : shots) {
    auto& m = models[s.camera.name];
    if (!m) m = std::make_unique<CameraModel>(s.camera, options.distortion_k1, options.distortion_k2);
  }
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

  // cameras.csv: measured (what the tags say) and true pose, side by side.
  std::ostringstream csv;
  csv << "image,vehicle,index,time_s,lat_deg,lon_deg,alt_m,height_m,yaw_deg,pitch_deg,roll_deg,"
         "true_lat_deg,true_lon_deg,true_alt_m,true_height_m,true_yaw_deg,true_pitch_deg,"
         "true_roll_deg,true_easting_m,true_northing_m,speed_mps,gsd_m\n";
  double gsd_sum = 0.0;
  for (const Shot& s : shots) {
    const mission::LatLon m = frame.ToLatLon(s.measured_utm);
    const mission::LatLon t = frame.ToLatLon(s.true_utm);
    const Eigen::Vector3d ma = AircraftAnglesDeg(s.measured_rpy);
    const Eigen::Vector3d ta = AircraftAnglesDeg(s.true_rpy);
    const double gsd = s.true_height_m / models.at(s.camera.name)->fx();
    gsd_sum += gsd;
    csv << PhotoName(s) << "," << s.vehicle << "," << s.index << "," << Fixed(s.t_s, 2) << ","
        << Fixed(m.lat_deg, 8) << "," << Fixed(m.lon_deg, 8) << ","
        << Fixed(ground_elevation_m + s.measured_height_m, 3) << ","
        << Fixed(s.measured_height_m, 3) << "," << Fixed(ma.x(), 3) << "," << Fixed(ma.y(), 3)
        << "," << Fixed(ma.z(), 3) << "," << Fixed(t.lat_deg, 8) << "," << Fixed(t.lon_deg, 8)
        << "," << Fixed(ground_elevation_m + s.true_height_m, 3) << ","
        << Fixed(s.true_height_m, 3) << "," << Fixed(ta.x(), 3) << "," << Fixed(ta.y(), 3) << ","
        << Fixed(ta.z(), 3) << "," << Fixed(s.true_utm.x(), 3) << "," << Fixed(s.true_utm.y(), 3)
        << "," << Fixed(s.true_velocity.norm(), 3) << "," << Fixed(gsd, 5) << "\n";
  }
  report.mean_gsd_m = shots.empty() ? 0.0 : gsd_sum / shots.size();
  WriteFileAtomic(dir / "cameras.csv", csv.str());

  std::ostringstream markers;
  markers << "name,kind,easting_m,northing_m,lat_deg,lon_deg,elevation_m,size_m\n";
  for (const Marker& m : truth.markers()) {
    const mission::LatLon ll = frame.ToLatLon(m.utm);
    markers << m.name << "," << (m.control ? "control" : "check") << "," << Fixed(m.utm.x(), 3)
            << "," << Fixed(m.utm.y(), 3) << "," << Fixed(ll.lat_deg, 8) << ","
            << Fixed(ll.lon_deg, 8) << "," << Fixed(ground_elevation_m, 3) << ","
            << Fixed(m.size_m, 2) << "\n";
  }
  WriteFileAtomic(dir / "markers.csv", markers.str());

  // gcp_list.txt (OpenDroneMap): CRS line, then geo_x geo_y geo_z im_x im_y
  // image gcp_name, one line per control marker seen in a photo.
  std::ostringstream gcp;
  gcp << "EPSG:" << frame.epsg() << "\n";
  for (const Marker& m : truth.markers()) {
    if (!m.control) continue;
    for (const Shot& s : shots) {
      const CameraModel& model = *models.at(s.camera.name);
      const CameraPose pose = TruePose(s);
      const Eigen::Vector3d p =
          pose.world_from_camera.transpose() *
          (Eigen::Vector3d(m.utm.x(), m.utm.y(), 0.0) - pose.position);
      cv::Point2d px;
      constexpr double kBorder = 20.0;
      if (!model.Project(p, &px) || px.x < kBorder || px.y < kBorder ||
          px.x > model.width() - kBorder || px.y > model.height() - kBorder) {
        continue;
      }
      gcp << Fixed(m.utm.x(), 3) << " " << Fixed(m.utm.y(), 3) << " "
          << Fixed(ground_elevation_m, 3) << " " << Fixed(px.x, 2) << " " << Fixed(px.y, 2) << " "
          << PhotoName(s) << " " << m.name << "\n";
      ++report.gcp_observations;
    }
  }
  WriteFileAtomic(dir / "gcp_list.txt", gcp.str());
  return report;
}

}  // namespace fleetmap::imaging
