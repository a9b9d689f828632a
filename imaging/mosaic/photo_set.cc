#include "imaging/mosaic/photo_set.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <chrono>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/input_file.h"
#include "imaging/exif_tags.h"
#include "imaging/mosaic/geo_file.h"
#include "imaging/mosaic/map_size.h"
#include "imaging/photo_intrinsics.h"
#include "core/error.h"
#include "core/text_format.h"

namespace fleetmap::imaging {
namespace {

bool IsImage(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".jpg" || e == ".jpeg" || e == ".tif" || e == ".tiff" || e == ".png";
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

// Whether the file's first bytes are a JPEG, PNG or TIFF signature. OpenCV
// picks its decoder by content, not by name, and some of its decoders
// (GDCM for DICOM, found by fuzz/fuzz_photo.cc) abort the process on a bad
// file: only these three formats reach it.
constexpr double kMaxPhotoPixels = 250e6;

enum class PhotoFormat { kNone, kJpeg, kPng, kTiff };

// What a file is by its first bytes, whatever its name says (a PNG renamed
// .jpg is a PNG).
PhotoFormat FormatOf(const std::filesystem::path& path) {
  unsigned char head[8] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(head), sizeof head);
  if (in.gcount() < 8) return PhotoFormat::kNone;
  const bool jpeg = head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF;
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  const bool png = std::equal(head, head + 8, kPng);
  const bool tiff = (head[0] == 'I' && head[1] == 'I' && (head[2] == 42 || head[2] == 43) &&
                     head[3] == 0) ||
                    (head[0] == 'M' && head[1] == 'M' && head[2] == 0 &&
                     (head[3] == 42 || head[3] == 43));
  return jpeg ? PhotoFormat::kJpeg : png ? PhotoFormat::kPng : tiff ? PhotoFormat::kTiff
                                                                : PhotoFormat::kNone;
}

// A file of the photo folder that is not used: a warning naming it, and
// its name and reason for the report.
void Skip(const std::filesystem::path& file, const std::string& why, PhotoSet* set) {
  const std::string name = Printable(file.filename().string());
  set->skipped.push_back({name, why});
  set->warnings.push_back(name + ": skipped, " + why);
}

}  // namespace

int ReducedColorFlag(int reduction) {
  switch (reduction) {
    case 8: return cv::IMREAD_REDUCED_COLOR_8;
    case 4: return cv::IMREAD_REDUCED_COLOR_4;
    case 2: return cv::IMREAD_REDUCED_COLOR_2;
    default: return cv::IMREAD_COLOR;
  }
}

cv::Mat DecodeImage(const std::filesystem::path& path, int flags) {
  try {
    return cv::imread(path.string(), flags);
  } catch (const cv::Exception&) {
    return cv::Mat();
  }
}

namespace {

// Why a photo's bytes cannot be used ("" when they can): its format, its
// tags, an image size no decoder should allocate, a truncated JPEG, data
// that does not decode. `probe` is the data decoded at 1/`reduction`.
std::string BytesProblem(const std::filesystem::path& path, const ProbeHook* hook,
                         std::optional<PhotoTags>* tags, int* reduction, cv::Mat* probe) {
  if (const std::optional<std::string> why = InputFileProblem(path, kMaxPhotoFileBytes)) return *why;
  const PhotoFormat format = FormatOf(path);
  if (format == PhotoFormat::kNone) return "not a JPEG, PNG or TIFF file (by its first bytes)";
  std::string exif_why;
  *tags = ReadPhotoTags(path, &exif_why);
  if (!*tags) return "not a readable image (" + exif_why + ")";
  // The decoders allocate what the header says: refuse absurd sizes
  // before decoding (the largest aerial cameras are about 150 MP).
  const PhotoTags& t = **tags;
  if (t.data_width_px <= 0 || t.data_height_px <= 0 ||
      static_cast<double>(t.data_width_px) * t.data_height_px > kMaxPhotoPixels) {
    return "its image size (" + std::to_string(t.data_width_px) + " x " +
           std::to_string(t.data_height_px) + " px) is unknown or too large to decode";
  }
  // A header can be fine while the data is truncated: decode a reduced
  // copy to be sure (cheap: the JPEG decoder scales by 8).
  if (format == PhotoFormat::kJpeg && !JpegIsComplete(path)) {
    return "the JPEG is truncated (no end-of-image marker)";
  }
  *reduction = hook && hook->reduction ? hook->reduction(t.data_width_px) : 8;
  *probe = DecodeImage(path, ReducedColorFlag(*reduction));
  if (probe->empty()) return "the image data cannot be decoded";
  return "";
}

// The photo's size as the decoders give it: the data's, turned by the
// Orientation tag (5 to 8 swap the sides; EXIF's pixel dimensions are the
// camera's and often outlive a resize), checked against the 1/`r` decode;
// its preview.
std::string SizeProblem(const PhotoTags& tags, const cv::Mat& probe, int r, Photo* p) {
  const bool turned = tags.orientation >= 5;
  p->width_px = turned ? tags.data_height_px : tags.data_width_px;
  p->height_px = turned ? tags.data_width_px : tags.data_height_px;
  if (p->width_px < 16 || p->height_px < 16 || p->width_px > 100000 || p->height_px > 100000 ||
      std::abs(probe.cols * r - p->width_px) > r || std::abs(probe.rows * r - p->height_px) > r) {
    return "its image data (" + std::to_string(probe.cols) + " x " + std::to_string(probe.rows) +
           " px at 1/" + std::to_string(r) + ") disagrees with its header (" + std::to_string(p->width_px) + " x " +
           std::to_string(p->height_px) + " px) or is out of range";
  }
  if (probe.cols > kPreviewWidthPx) {
    const int h = std::max(1, probe.rows * kPreviewWidthPx / probe.cols);
    cv::resize(probe, p->preview, cv::Size(kPreviewWidthPx, h), 0, 0, cv::INTER_AREA);
  } else {
    p->preview = probe;
  }
  return "";
}

// The geotag: geo.txt's (with EXIF's altitude when it has none), else
// EXIF's; "" or why there is none usable.
std::string GeotagProblem(const PhotoTags& tags, const std::optional<Geotag>& sidecar,
                          Geotag* tag) {
  if (sidecar) {
    *tag = *sidecar;
    if (!tag->has_altitude && tags.has_gps && tags.has_altitude) {
      tag->alt_m = tags.alt_m;  // geo.txt without z: the altitude from EXIF
      tag->has_altitude = true;
    }
  } else if (tags.has_gps) {
    *tag = {tags.lat_deg, tags.lon_deg, tags.alt_m, tags.has_heading, tags.heading_deg,
            tags.has_altitude, tags.gps_reference_problem};
  } else {
    return "no GPS geotag in EXIF or geo.txt";
  }
  if (!std::isfinite(tag->lat_deg) || !std::isfinite(tag->lon_deg) ||
      !std::isfinite(tag->alt_m) || std::abs(tag->lat_deg) > 84 || std::abs(tag->lon_deg) > 180 ||
      std::abs(tag->alt_m) > 20000 || !std::isfinite(tag->heading_deg)) {
    std::ostringstream s;
    s << "its geotag is out of range (lat " << tag->lat_deg << ", lon " << tag->lon_deg
      << ", alt " << tag->alt_m << " m; UTM needs |lat| <= 84)";
    return s.str();
  }
  return "";
}

// Where the camera looked: the geotag's altitude and heading, else the
// gimbal's yaw, else the aircraft's (a fixed camera looks where the drone
// does); the gimbal's attitude; the time.
void TakeAttitude(const PhotoTags& tags, const Geotag& tag, Photo* p) {
  p->gps.z() = tag.alt_m;
  p->has_altitude = tag.has_altitude;
  p->has_heading = tag.has_heading;
  p->heading_deg = tag.heading_deg;
  if (!p->has_heading && (tags.has_gimbal || tags.has_flight_yaw)) {
    p->has_heading = true;
    p->heading_deg = tags.has_gimbal ? tags.gimbal_yaw_deg : tags.flight_yaw_deg;
  }
  p->has_attitude = tags.has_gimbal;
  p->pitch_deg = tags.gimbal_pitch_deg;
  p->roll_deg = tags.gimbal_roll_deg;
  p->has_relative_altitude = tags.has_relative_altitude;
  p->relative_altitude_m = tags.relative_altitude_m;
  p->capture_time = tags.date_time;
  p->exposure_time_s = tags.exposure_time_s;
  p->has_speed = tags.has_speed;
  p->speed_mps = tags.speed_mps;
}

// Intrinsics for the stored pixels, then turned with them; a focal length
// from 1/20 to 20 times the diagonal, anything else being a broken tag,
// not a lens. "" or why not.
std::string IntrinsicsProblem(const PhotoTags& tags,
                              const std::optional<mission::Camera>& fallback_camera,
                              double sensor_width_mm, Photo* p) {
  std::string why;
  const std::optional<FocalEstimate> focal = EstimateFocal(
      tags, tags.data_width_px, tags.data_height_px, sensor_width_mm, fallback_camera, &why);
  if (!focal) return why;
  const bool turned = tags.orientation >= 5;
  p->focal_px = turned ? focal->focal_px * focal->aspect : focal->focal_px;
  p->aspect = turned ? 1.0 / focal->aspect : focal->aspect;
  p->focal_source = focal->source;
  const double diag_px = std::hypot(p->width_px, p->height_px);
  if (!std::isfinite(p->focal_px) || p->focal_px < diag_px / 20 || p->focal_px > diag_px * 20 ||
      !std::isfinite(p->aspect) || p->aspect < 0.5 || p->aspect > 2) {
    std::ostringstream s;
    s << "its focal length (" << p->focal_px << " px for a " << p->width_px
      << " px wide image) is out of range";
    return s.str();
  }
  std::ostringstream key;
  key << tags.make << "/" << tags.model << "/" << p->width_px << "x" << p->height_px << "/"
      << std::lround(p->focal_px);
  p->camera_key = key.str();
  return "";
}

// The file's size and modification time now; false when it cannot be read.
bool FileStamp(const std::filesystem::path& path, std::uintmax_t* bytes, std::int64_t* time_ns) {
  std::error_code ec;
  *bytes = std::filesystem::file_size(path, ec);
  if (ec) return false;
  const auto time = std::filesystem::last_write_time(path, ec);
  if (ec) return false;
  *time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count();
  return true;
}

}  // namespace

std::optional<Photo> ReadPhoto(const std::filesystem::path& path,
                               const std::optional<Geotag>& sidecar,
                               const std::optional<mission::Camera>& fallback_camera,
                               double sensor_width_mm, Geotag* geotag, std::string* why,
                               const ProbeHook* hook) {
  std::optional<PhotoTags> tags;
  cv::Mat probe;
  int reduction = 8;
  Photo p;
  p.path = path;
  p.name = path.filename().string();
  // Stamped before it is read: a change while it is read shows later.
  const bool stamped = FileStamp(path, &p.file_bytes, &p.file_time_ns);
  Geotag tag;
  *why = BytesProblem(path, hook, &tags, &reduction, &probe);
  if (why->empty() && !stamped) *why = "its size and time cannot be read";
  if (why->empty()) *why = SizeProblem(*tags, probe, reduction, &p);
  if (why->empty()) *why = GeotagProblem(*tags, sidecar, &tag);
  if (!why->empty()) return std::nullopt;
  TakeAttitude(*tags, tag, &p);
  *why = IntrinsicsProblem(*tags, fallback_camera, sensor_width_mm, &p);
  if (!why->empty()) return std::nullopt;
  if (geotag) *geotag = tag;
  if (hook && hook->seen) hook->seen(path, probe, reduction);
  return p;
}

namespace {

// The folder's image files, sorted; each entry that is not a readable
// regular file skipped with a warning naming it.
std::vector<std::filesystem::path> ImageFiles(const std::filesystem::path& dir, PhotoSet* set) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw Error(ErrorSource::kMosaic, dir.string() + ": not a folder of photos");
  }
  // A folder is whatever a user copied there: unreadable entries, links
  // that loop or lead nowhere. Each is a warning naming it, never the end.
  std::vector<std::filesystem::path> files;
  std::filesystem::directory_iterator listing(dir, ec);
  if (ec) {
    throw Error(ErrorSource::kMosaic, Printable(dir.string(), 400) + ": cannot read the photo folder (" +
                              ec.message() + ")");
  }
  for (const std::filesystem::directory_iterator end; listing != end; listing.increment(ec)) {
    const std::filesystem::directory_entry& e = *listing;
    if (!IsImage(e.path()) || e.path().filename() == "truth.tif") continue;
    std::error_code entry_ec;
    const bool regular = e.is_regular_file(entry_ec);
    if (entry_ec) {
      Skip(e.path(), entry_ec.message(), set);
      continue;
    }
    if (regular) {
      files.push_back(e.path());
    } else {
      Skip(e.path(), "not a file (a folder, or a link that leads nowhere)", set);
    }
  }
  if (ec) {
    throw Error(ErrorSource::kMosaic, Printable(dir.string(), 400) + ": the photo folder cannot be read to "
                              "its end (" + ec.message() + ")");
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A photo that could be used, with its geotag.
struct Geo {
  Photo photo;
  Geotag tag;
};

// Every file read (in parallel: the checks decode a reduced copy), in name
// order; those that cannot be used skipped with the reason.
std::vector<Geo> ReadPhotos(const std::vector<std::filesystem::path>& files,
                            const std::map<std::string, Geotag>& sidecar,
                            const std::optional<mission::Camera>& fallback_camera,
                            double sensor_width_mm, const ProbeHook* hook, PhotoSet* set) {
  struct Read {
    std::optional<Photo> photo;
    Geotag tag;
    std::string why;
  };
  std::vector<Read> read(files.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(files.size())), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      const auto side = sidecar.find(files[k].filename().string());
      read[k].photo = ReadPhoto(
          files[k], side == sidecar.end() ? std::nullopt : std::optional<Geotag>(side->second),
          fallback_camera, sensor_width_mm, &read[k].tag, &read[k].why, hook);
    }
  });
  std::vector<Geo> found;
  for (size_t k = 0; k < files.size(); ++k) {
    if (!read[k].photo) {
      Skip(files[k], read[k].why, set);
      continue;
    }
    found.push_back({std::move(*read[k].photo), read[k].tag});
  }
  return found;
}

// "a.jpg, b.jpg, c.jpg and 9 more": the photos a warning is about.
std::string SomeNames(const std::vector<std::string>& names) {
  constexpr size_t kNamed = 3;
  std::string text;
  for (size_t i = 0; i < names.size() && i < kNamed; ++i) text += (i ? ", " : "") + names[i];
  if (names.size() > kNamed) text += " and " + std::to_string(names.size() - kNamed) + " more";
  return text;
}

// Photos whose EXIF GPS lost its hemisphere (N/S, E/W) are read as north
// and east: stripped by a tool, a site west of Greenwich mapped hundreds of km
// east, in another zone, without a word.
void WarnOfGuessedHemispheres(const std::vector<Geo>& found, PhotoSet* set) {
  std::vector<std::string> guessed;
  std::string example;
  for (const Geo& g : found) {
    if (g.tag.reference_problem.empty()) continue;
    guessed.push_back(g.photo.name);
    if (example.empty()) example = g.tag.reference_problem;
  }
  if (guessed.empty()) return;
  set->warnings.push_back(
      std::to_string(guessed.size()) + " of " + std::to_string(found.size()) +
      " photos have EXIF GPS without its hemisphere (" + example + "): " + SomeNames(guessed) +
      "; they are read as north and east. If the site is south of the equator or west of "
      "Greenwich they are placed wrong: give their positions in geo.txt");
}

// Geotags in two UTM zones or hemispheres, with a gap between them wider
// than a survey leaves between photos: two sites, or geotags that lie.
// A set that crosses a zone's edge along its strips is not flagged.
void WarnOfSplitZones(const std::vector<Geo>& found, PhotoSet* set) {
  constexpr double kGapM = 1000.0;
  const auto side = [](const Geotag& t) { return std::make_pair(mission::UtmZoneOf(t.lon_deg), t.lat_deg >= 0); };
  const auto first = side(found.front().tag);
  std::vector<std::string> apart;
  double gap_m = std::numeric_limits<double>::infinity();
  for (const Geo& a : found) {
    if (side(a.tag) == first) continue;
    apart.push_back(a.photo.name);
    for (const Geo& b : found) {
      if (side(b.tag) == first) gap_m = std::min(gap_m, (a.photo.gps - b.photo.gps).head<2>().norm());
    }
  }
  if (apart.empty() || gap_m < kGapM) return;
  set->warnings.push_back(
      "the photos lie in two UTM zones or hemispheres, " + Fixed(gap_m / 1000.0, 1) +
      " km apart at the nearest: " + std::to_string(apart.size()) + " photo(s) (" +
      SomeNames(apart) + ") are away from the other " + std::to_string(found.size() - apart.size()) +
      " (two sites, or geotags that lost their hemisphere?); map each site's photos alone");
}

// Photos more than kMaxPhotoSpanM apart are two sites (or geotags that
// lie): one map of both was mostly empty, and too large to write.
void RequireOneSite(const std::filesystem::path& dir, const PhotoSet& set) {
  const Photo* a = &set.photos.front();
  const Photo* b = a;
  double span_m = 0.0;
  for (const Photo& p : set.photos) {
    const double d = (p.gps - set.photos.front().gps).head<2>().norm();
    if (d > span_m) span_m = d, b = &p;
  }
  for (const Photo& p : set.photos) {
    const double d = (p.gps - b->gps).head<2>().norm();
    if (d > span_m) span_m = d, a = &p;
  }
  if (!(span_m > kMaxPhotoSpanM)) return;
  std::string message = Printable(dir.string(), 400) + ": the photos span " +
                        Fixed(span_m / 1000.0, 1) + " km (" + Printable(a->name) + " to " +
                        Printable(b->name) +
                        "): two sites, or geotags that lie? fleetmap maps one site of at most " +
                        Fixed(kMaxPhotoSpanM / 1000.0, 0) + " km: map each site's photos alone";
  for (const std::string& w : set.warnings) message += "\n  " + w;  // a lost hemisphere, say
  throw Error(ErrorSource::kMosaic, message);
}

// The photos in the UTM zone of their geotags' centroid; an error when
// their geotags give no baseline to scale and place the map by.
void PlacePhotos(const std::filesystem::path& dir, std::vector<Geo> found, PhotoSet* set) {
  double lat = 0, lon = 0;
  for (const Geo& g : found) {
    lat += g.tag.lat_deg / found.size();
    lon += g.tag.lon_deg / found.size();
  }
  set->frame = mission::GeoFrame::ForCentroid({lat, lon});
  for (Geo& g : found) {
    const mission::Utm u = set->frame.ToUtm({g.tag.lat_deg, g.tag.lon_deg});
    g.photo.gps.x() = u.x();
    g.photo.gps.y() = u.y();
    set->photos.push_back(g.photo);
  }
  WarnOfSplitZones(found, set);
  // Photos all tagged at one spot (a camera that kept its first fix) give
  // no spread.
  Eigen::Vector2d lo = set->photos.front().gps.head<2>(), hi = lo;
  for (const Photo& p : set->photos) {
    lo = lo.cwiseMin(p.gps.head<2>());
    hi = hi.cwiseMax(p.gps.head<2>());
  }
  RequireOneSite(dir, *set);
  if ((hi - lo).norm() < 1.0) {
    throw Error(ErrorSource::kMosaic, Printable(dir.string(), 400) + ": the geotags of all " +
                              std::to_string(set->photos.size()) + " photos lie within " +
                              Fixed((hi - lo).norm(), 2) +
                              " m of each other, so they give no baseline to scale and place "
                              "the map by (did the camera keep one GPS fix?)");
  }
}

// One line of OpenDroneMap's gcp_list.txt (geo_x geo_y geo_z im_x im_y
// image [name]) as a ground control point of a photo of the set; a
// warning for a line that is not one.
void ReadGcpLine(const std::string& file, int n, const std::string& line,
                 const std::map<std::string, int>& index, PhotoSet* set) {
  std::istringstream s(line);
  GcpObservation o;
  std::string image;
  if (!(s >> o.world.x() >> o.world.y() >> o.world.z() >> o.u_px >> o.v_px >> image)) {
    if (!line.empty()) {
      set->warnings.push_back(file + ":" + std::to_string(n) +
                              ": not 'geo_x geo_y geo_z im_x im_y image'; line ignored");
    }
    return;
  }
  s >> o.name;
  // A UTM easting and northing, a height on Earth, a pixel: anything
  // else is a typo that would wreck the bundle adjustment.
  const bool plausible = std::abs(o.world.x()) < 1e7 && std::abs(o.world.y()) < 2e7 &&
                         std::abs(o.world.z()) < 1e4 && std::isfinite(o.u_px) &&
                         std::isfinite(o.v_px) && o.u_px >= 0 && o.v_px >= 0 && o.u_px < 1e5 &&
                         o.v_px < 1e5;
  if (!plausible) {
    set->warnings.push_back(file + ":" + std::to_string(n) +
                            ": the values are not a UTM point (|x| < 1e7 m, |y| < 2e7 m, "
                            "|z| < 1e4 m) and a pixel; line ignored");
    return;
  }
  const auto it = index.find(image);
  if (it == index.end()) return;
  o.photo = it->second;
  set->gcps.push_back(o);
}

// Ground control, OpenDroneMap's format: a CRS line, then a point a line;
// ignored, with a warning, in another CRS than the photos'.
void ReadGcps(const std::filesystem::path& gcp_file, PhotoSet* set) {
  RequireInputFileIfPresent(gcp_file, kMaxSidecarFileBytes, "the ground control file",
                            ErrorSource::kMosaic);
  std::ifstream gcp(gcp_file);
  if (gcp_file.empty() || !gcp) return;
  std::string line;
  std::getline(gcp, line);
  int epsg = 0;
  if (line.rfind("EPSG:", 0) == 0) epsg = std::atoi(line.c_str() + 5);
  const std::string name = gcp_file.filename().string();
  if (epsg != set->frame.epsg()) {
    set->warnings.push_back(name + ": CRS '" + line + "' is not the photos' EPSG:" +
                            std::to_string(set->frame.epsg()) + "; ground control ignored");
    return;
  }
  std::map<std::string, int> index;
  for (size_t i = 0; i < set->photos.size(); ++i) {
    index[set->photos[i].name] = static_cast<int>(i);
  }
  for (int n = 2; std::getline(gcp, line); ++n) ReadGcpLine(name, n, line, index, set);
}

}  // namespace

PhotoSet LoadPhotoSet(const std::filesystem::path& dir,
                      const std::optional<mission::Camera>& fallback_camera,
                      double sensor_width_mm, const std::filesystem::path& gcp_file,
                      const std::filesystem::path& geo_file, const ProbeHook* hook) {
  PhotoSet set;
  const std::vector<std::filesystem::path> files = ImageFiles(dir, &set);
  set.image_files = files;
  const std::map<std::string, Geotag> sidecar = ReadGeoFile(geo_file, &set.warnings);
  std::vector<Geo> found = ReadPhotos(files, sidecar, fallback_camera, sensor_width_mm, hook, &set);
  if (found.size() < 2) {
    std::string msg = dir.string() + ": " + std::to_string(found.size()) +
                      " usable photo(s) of " + std::to_string(files.size()) +
                      " image file(s); fleetmap needs at least 2 to place them";
    for (const std::string& w : set.warnings) msg += "\n  " + w;
    throw Error(ErrorSource::kMosaic, msg);
  }
  WarnOfGuessedHemispheres(found, &set);
  PlacePhotos(dir, std::move(found), &set);
  ReadGcps(gcp_file, &set);
  return set;
}

void RequireUnchangedSince(const PhotoSet& set, const std::filesystem::path& dir) {
  std::vector<std::string> changed;
  for (const Photo& p : set.photos) {
    std::uintmax_t bytes = 0;
    std::int64_t time_ns = 0;
    if (!FileStamp(p.path, &bytes, &time_ns) || bytes != p.file_bytes || time_ns != p.file_time_ns) {
      changed.push_back(Printable(p.name));
    }
  }
  const std::set<std::filesystem::path> known(set.image_files.begin(), set.image_files.end());
  PhotoSet listing;
  std::vector<std::string> added;
  for (const std::filesystem::path& f : ImageFiles(dir, &listing)) {
    if (!known.count(f)) added.push_back(Printable(f.filename().string()));
  }
  if (changed.empty() && added.empty()) return;
  std::string what;
  if (!changed.empty()) {
    what = std::to_string(changed.size()) + " photo(s) changed or went away since they were read (" +
           SomeNames(changed) + ")";
  }
  if (!added.empty()) {
    what += (what.empty() ? "" : ", and ") + std::to_string(added.size()) +
            " image file(s) appeared (" + SomeNames(added) + ")";
  }
  throw Error(ErrorSource::kMosaic, Printable(dir.string(), 400) + ": " + what +
                                        " while the photos were mapped: are they still being "
                                        "copied? Map them once the copy is complete");
}

std::vector<int> CaptureOrder(const PhotoSet& set) {
  std::vector<int> order(set.photos.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(set.photos[a].capture_time, set.photos[a].name) <
           std::tie(set.photos[b].capture_time, set.photos[b].name);
  });
  return order;
}

}  // namespace fleetmap::imaging
