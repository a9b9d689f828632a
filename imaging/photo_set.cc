#include "imaging/photo_set.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "imaging/exif_tags.h"
#include "mission/error.h"

namespace fleetmap::imaging {
namespace {

bool IsImage(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".jpg" || e == ".jpeg" || e == ".tif" || e == ".tiff" || e == ".png";
}

struct CsvTag {
  double lat = 0, lon = 0, alt = 0, heading = 0;
};

// cameras.csv (fleetmap's sidecar): image -> measured geotag.
std::map<std::string, CsvTag> ReadSidecar(const std::filesystem::path& path) {
  std::map<std::string, CsvTag> out;
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  {
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) cols.push_back(c);
  }
  auto col = [&](const char* name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
  };
  const int ci = col("image"), clat = col("lat_deg"), clon = col("lon_deg"), calt = col("alt_m"),
            cyaw = col("yaw_deg");
  if (ci < 0 || clat < 0 || clon < 0 || calt < 0) return out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) f.push_back(c);
    if (static_cast<int>(f.size()) != static_cast<int>(cols.size())) continue;
    CsvTag t;
    try {
      t.lat = std::stod(f[clat]);
      t.lon = std::stod(f[clon]);
      t.alt = std::stod(f[calt]);
      t.heading = cyaw >= 0 ? std::stod(f[cyaw]) : 0.0;
    } catch (const std::exception&) {
      continue;
    }
    out[f[ci]] = t;
  }
  return out;
}

// A JPEG ends with the end-of-image marker FF D9 (trailing padding aside);
// a truncated file does not, though decoders still return a picture.
bool JpegIsComplete(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  if (size < 4) return false;
  const std::streamoff tail = std::min<std::streamoff>(size, 64);
  std::string bytes(static_cast<size_t>(tail), '\0');
  in.seekg(size - tail);
  in.read(bytes.data(), tail);
  size_t end = bytes.size();
  while (end > 0 && (bytes[end - 1] == '\0' || bytes[end - 1] == '\n')) --end;
  return end >= 2 && static_cast<unsigned char>(bytes[end - 2]) == 0xFF &&
         static_cast<unsigned char>(bytes[end - 1]) == 0xD9;
}

bool IsJpeg(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".jpg" || e == ".jpeg";
}

}  // namespace

PhotoSet LoadPhotoSet(const std::filesystem::path& dir,
                      const std::optional<mission::Camera>& fallback_camera,
                      const std::filesystem::path& gcp_file) {
  PhotoSet set;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw Error("mosaic", dir.string() + ": not a folder of photos");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && IsImage(e.path()) && e.path().filename() != "truth.tif") {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  const std::map<std::string, CsvTag> sidecar = ReadSidecar(dir / "cameras.csv");
  struct Geo {
    Photo photo;
    double lat, lon;
  };
  std::vector<Geo> found;
  for (const auto& path : files) {
    const std::string name = path.filename().string();
    std::string why;
    const std::optional<PhotoTags> tags = ReadPhotoTags(path, &why);
    if (!tags) {
      set.warnings.push_back(name + ": skipped, not a readable image (" + why + ")");
      continue;
    }
    // A header can be fine while the data is truncated: decode a reduced
    // copy to be sure (cheap: the JPEG decoder scales by 8).
    if (IsJpeg(path) && !JpegIsComplete(path)) {
      set.warnings.push_back(name + ": skipped, the JPEG is truncated (no end-of-image marker)");
      continue;
    }
    const cv::Mat probe = cv::imread(path.string(), cv::IMREAD_REDUCED_GRAYSCALE_8);
    if (probe.empty()) {
      set.warnings.push_back(name + ": skipped, the image data cannot be decoded");
      continue;
    }
    Geo g;
    Photo& p = g.photo;
    p.path = path;
    p.name = name;
    p.width_px = tags->width_px;
    p.height_px = tags->height_px;
    const auto side = sidecar.find(name);
    if (side != sidecar.end()) {
      g.lat = side->second.lat;
      g.lon = side->second.lon;
      p.gps.z() = side->second.alt;
      p.has_heading = true;
      p.heading_deg = side->second.heading;
    } else if (tags->has_gps) {
      g.lat = tags->lat_deg;
      g.lon = tags->lon_deg;
      p.gps.z() = tags->alt_m;
      p.has_heading = tags->has_heading;
      p.heading_deg = tags->heading_deg;
    } else {
      set.warnings.push_back(name + ": skipped, no GPS geotag in EXIF or cameras.csv");
      continue;
    }
    // Intrinsics: EXIF first, the configured camera otherwise.
    const double diag_px = std::hypot(p.width_px, p.height_px);
    if (tags->focal_length_mm > 0 && tags->sensor_width_mm > 0) {
      p.focal_px = tags->focal_length_mm / tags->sensor_width_mm * p.width_px;
      if (tags->sensor_height_mm > 0) {
        p.aspect = (tags->focal_length_mm / tags->sensor_height_mm * p.height_px) / p.focal_px;
      }
    } else if (tags->focal_length_35mm > 0) {
      p.focal_px = tags->focal_length_35mm / 43.2666 * diag_px;
    } else if (fallback_camera && fallback_camera->width_px == p.width_px) {
      p.focal_px = fallback_camera->FocalPx();
      p.aspect = (fallback_camera->focal_length_mm / fallback_camera->sensor_height_mm *
                  fallback_camera->height_px) / p.focal_px;
    } else {
      set.warnings.push_back(name + ": skipped, no focal length in EXIF and no camera configured");
      continue;
    }
    std::ostringstream key;
    key << tags->make << "/" << tags->model << "/" << p.width_px << "x" << p.height_px << "/"
        << std::lround(p.focal_px);
    p.camera_key = key.str();
    found.push_back(g);
  }
  if (found.size() < 2) {
    std::string msg = dir.string() + ": " + std::to_string(found.size()) +
                      " usable photo(s) of " + std::to_string(files.size()) +
                      " image file(s); a mosaic needs at least 2";
    for (const std::string& w : set.warnings) msg += "\n  " + w;
    throw Error("mosaic", msg);
  }
  double lat = 0, lon = 0;
  for (const Geo& g : found) {
    lat += g.lat / found.size();
    lon += g.lon / found.size();
  }
  set.frame = mission::GeoFrame::ForCentroid({lat, lon});
  std::map<std::string, int> index;
  for (Geo& g : found) {
    const mission::Utm u = set.frame.ToUtm({g.lat, g.lon});
    g.photo.gps.x() = u.x();
    g.photo.gps.y() = u.y();
    index[g.photo.name] = static_cast<int>(set.photos.size());
    set.photos.push_back(g.photo);
  }

  // Ground control, OpenDroneMap's format: a CRS line, then
  // geo_x geo_y geo_z im_x im_y image [name].
  std::ifstream gcp(gcp_file);
  if (!gcp_file.empty() && gcp) {
    std::string line;
    std::getline(gcp, line);
    int epsg = 0;
    if (line.rfind("EPSG:", 0) == 0) epsg = std::atoi(line.c_str() + 5);
    if (epsg != set.frame.epsg()) {
      set.warnings.push_back(gcp_file.filename().string() + ": CRS '" + line +
                             "' is not the photos' EPSG:" + std::to_string(set.frame.epsg()) +
                             "; ground control ignored");
    } else {
      int n = 1;
      while (std::getline(gcp, line)) {
        ++n;
        std::istringstream s(line);
        GcpObservation o;
        std::string image;
        if (!(s >> o.world.x() >> o.world.y() >> o.world.z() >> o.u_px >> o.v_px >> image)) {
          if (!line.empty()) {
            set.warnings.push_back(gcp_file.filename().string() + ":" + std::to_string(n) +
                                   ": not 'geo_x geo_y geo_z im_x im_y image'; line ignored");
          }
          continue;
        }
        s >> o.name;
        const auto it = index.find(image);
        if (it == index.end()) continue;
        o.photo = it->second;
        set.gcps.push_back(o);
      }
    }
  }
  return set;
}

}  // namespace fleetmap::imaging
