#pragma once
// What a capture writes beside its photos, each as text for the stage to
// put where its reader looks: OpenDroneMap's project files (gcp_list.txt and
// geo.txt beside images/) and fleetmap's ground truth (cameras.csv,
// markers.csv in truth/).
#include <string>
#include <vector>

#include "imaging/capture/capture.h"
#include "imaging/capture/ground_truth.h"
#include "mission/geo_frame.h"

namespace fleetmap::imaging {

/// cameras.csv: each photo's measured pose (what its tags say) and true
/// pose side by side, its speed and GSD.
std::string CamerasCsv(const std::vector<Shot>& shots, const mission::GeoFrame& frame,
                       double ground_elevation_m);

/// markers.csv: every surveyed ground marker (control and check), true.
std::string MarkersCsv(const GroundTruth& truth, const mission::GeoFrame& frame,
                       double ground_elevation_m);

/// OpenDroneMap's gcp_list.txt: `EPSG:<utm>`, then `geo_x geo_y geo_z im_x
/// im_y image gcp_name` for every control marker in every photo that sees
/// it (pixel coordinates from the image's top-left corner; the first
/// pixel's centre at 0.5, 0.5). `observations` gets the lines written.
std::string GcpList(const GroundTruth& truth, const std::vector<Shot>& shots,
                    const CaptureOptions& options, const mission::GeoFrame& frame,
                    double ground_elevation_m, int* observations);

/// OpenDroneMap's geo.txt: `EPSG:4326`, then `image lon lat alt yaw pitch
/// roll horizontal_accuracy vertical_accuracy` per photo, all measured:
/// alt above sea level as in EXIF; yaw clockwise from north with the top of
/// the image forward, pitch 0 for a level (nadir) camera, positive nose up,
/// roll positive right wing down, degrees (OpenDroneMap's convention); the
/// GPS's 1-sigma errors, m.
std::string GeoTxt(const std::vector<Shot>& shots, const mission::GeoFrame& frame,
                   double ground_elevation_m, double gps_sigma_m, double gps_vertical_sigma_m);

}  // namespace fleetmap::imaging
