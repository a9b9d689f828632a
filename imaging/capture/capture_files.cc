#include "imaging/capture/capture_files.h"

#include <sstream>

#include "core/text_format.h"

namespace fleetmap::imaging {

std::string CamerasCsv(const std::vector<Shot>& shots, const mission::GeoFrame& frame,
                       double ground_elevation_m) {
  std::ostringstream csv;
  csv << "image,vehicle,index,time_s,lat_deg,lon_deg,alt_m,height_m,yaw_deg,pitch_deg,roll_deg,"
         "true_lat_deg,true_lon_deg,true_alt_m,true_height_m,true_yaw_deg,true_pitch_deg,"
         "true_roll_deg,true_easting_m,true_northing_m,speed_mps,gsd_m\n";
  for (const Shot& s : shots) {
    const mission::LatLon m = frame.ToLatLon(s.measured_utm);
    const mission::LatLon t = frame.ToLatLon(s.true_utm);
    const Eigen::Vector3d ma = AircraftAnglesDeg(s.measured_rpy);
    const Eigen::Vector3d ta = AircraftAnglesDeg(s.true_rpy);
    csv << PhotoName(s) << "," << s.vehicle << "," << s.index << "," << Fixed(s.t_s, 2) << ","
        << Fixed(m.lat_deg, 8) << "," << Fixed(m.lon_deg, 8) << ","
        << Fixed(ground_elevation_m + s.measured_height_m, 3) << ","
        << Fixed(s.measured_height_m, 3) << "," << Fixed(ma.x(), 3) << "," << Fixed(ma.y(), 3)
        << "," << Fixed(ma.z(), 3) << "," << Fixed(t.lat_deg, 8) << "," << Fixed(t.lon_deg, 8)
        << "," << Fixed(ground_elevation_m + s.true_height_m, 3) << ","
        << Fixed(s.true_height_m, 3) << "," << Fixed(ta.x(), 3) << "," << Fixed(ta.y(), 3) << ","
        << Fixed(ta.z(), 3) << "," << Fixed(s.true_utm.x(), 3) << "," << Fixed(s.true_utm.y(), 3)
        << "," << Fixed(s.true_velocity.norm(), 3) << ","
        << Fixed(ShotGsdM(s), 5) << "\n";
  }
  return csv.str();
}

std::string MarkersCsv(const GroundTruth& truth, const mission::GeoFrame& frame,
                       double ground_elevation_m) {
  std::ostringstream markers;
  markers << "name,kind,easting_m,northing_m,lat_deg,lon_deg,elevation_m,size_m\n";
  for (const Marker& m : truth.markers()) {
    const mission::LatLon ll = frame.ToLatLon(m.utm);
    markers << m.name << "," << (m.control ? "control" : "check") << "," << Fixed(m.utm.x(), 3)
            << "," << Fixed(m.utm.y(), 3) << "," << Fixed(ll.lat_deg, 8) << ","
            << Fixed(ll.lon_deg, 8) << "," << Fixed(ground_elevation_m, 3) << ","
            << Fixed(m.size_m, 2) << "\n";
  }
  return markers.str();
}

std::string GcpList(const GroundTruth& truth, const std::vector<Shot>& shots,
                    const CaptureOptions& options, const mission::GeoFrame& frame,
                    double ground_elevation_m, int* observations) {
  const auto models = CameraModels(shots, options);
  std::ostringstream gcp;
  gcp << "EPSG:" << frame.epsg() << "\n";
  *observations = 0;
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
      ++*observations;
    }
  }
  return gcp.str();
}

std::string GeoTxt(const std::vector<Shot>& shots, const mission::GeoFrame& frame,
                   double ground_elevation_m, double gps_sigma_m, double gps_vertical_sigma_m) {
  std::ostringstream geo;
  geo << "EPSG:4326\n";
  for (const Shot& s : shots) {
    const mission::LatLon m = frame.ToLatLon(s.measured_utm);
    const Eigen::Vector3d a = AircraftAnglesDeg(s.measured_rpy);  // heading, pitch, roll
    geo << PhotoName(s) << " " << Fixed(m.lon_deg, 8) << " " << Fixed(m.lat_deg, 8) << " "
        << Fixed(ground_elevation_m + s.measured_height_m, 3) << " " << Fixed(a.x(), 3) << " "
        << Fixed(a.y(), 3) << " " << Fixed(a.z(), 3) << " " << Fixed(gps_sigma_m, 2) << " "
        << Fixed(gps_vertical_sigma_m, 2) << "\n";
  }
  return geo.str();
}

}  // namespace fleetmap::imaging
