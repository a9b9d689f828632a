#include "imaging/exif_tags.h"

#include <cmath>
#include <cstdio>
#include <exiv2/exiv2.hpp>
#include <mutex>

#include "core/error.h"
#include "core/text_format.h"

namespace fleetmap::imaging {
namespace {

// exiv2 keeps global state (its type registry, the XMP toolkit); serialise.
std::mutex& ExivMutex() {
  static std::mutex m;
  return m;
}

std::string Rational(double v, int denominator) {
  return std::to_string(static_cast<long long>(std::llround(v * denominator))) + "/" +
         std::to_string(denominator);
}

// Degrees as three rationals: d/1 m/1 s*10000/10000 (0.00001" resolution).
std::string Dms(double deg) {
  deg = std::fabs(deg);
  const int d = static_cast<int>(deg);
  const double mf = (deg - d) * 60.0;
  const int m = static_cast<int>(mf);
  const double s = (mf - m) * 60.0;
  return std::to_string(d) + "/1 " + std::to_string(m) + "/1 " + Rational(s, 100000);
}

double FromDms(const Exiv2::Value& v) {
  if (v.count() < 1) return NAN;
  double out = 0.0, scale = 1.0;
  for (long i = 0; i < v.count() && i < 3; ++i) {
    const Exiv2::Rational r = v.toRational(i);
    if (r.second == 0) return NAN;
    out += static_cast<double>(r.first) / r.second * scale;
    scale /= 60.0;
  }
  return out;
}

// -1 for the reference's second letter (S, W), else 1; a reference that
// is missing or neither letter is read as the first (N, E) and said so in
// `problem`: photos whose tags were stripped of it map a hemisphere away.
double HemisphereSign(const Exiv2::Exifdatum* ref, const char* tag, char plus, char minus,
                      std::string* problem) {
  const std::string value = ref ? ref->toString() : "";
  if (value.size() == 1 && value[0] == minus) return -1.0;
  if (value.size() == 1 && value[0] == plus) return 1.0;
  if (!problem->empty()) *problem += ", ";
  *problem += ref ? tag + std::string(" '") + Printable(value, 8) + "' is neither " + plus + " nor " + minus
                  : "no " + std::string(tag);
  return 1.0;
}

long AsInt(const Exiv2::Exifdatum& d) {
  if (d.count() < 1) return -1;  // a tag with no value
#if EXIV2_TEST_VERSION(0, 28, 0)
  return static_cast<long>(d.toInt64());
#else
  return d.toLong();
#endif
}

// DJI's XMP namespace under the prefix DJI writes; exiv2 registers it
// when it parses a packet that uses it, and writing needs it registered.
void RegisterDjiNamespace() {
  static const bool once = [] {
    Exiv2::XmpProperties::registerNs(kDjiXmpNamespace, "drone-dji");
    return true;
  }();
  (void)once;
}

// A number written as XMP text ("+60.20", "-89.90"); NaN when it is not one.
double XmpNumber(const Exiv2::XmpData& xmp, const char* key) {
  const auto it = xmp.findKey(Exiv2::XmpKey(key));
  if (it == xmp.end()) return NAN;
  const std::string text = it->toString();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && std::isfinite(v) ? v : NAN;
}

// The DJI XMP fields of `t` that are set.
void WriteDjiXmp(const PhotoTags& t, Exiv2::XmpData* xmp) {
  RegisterDjiNamespace();
  auto put = [&](const char* key, double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%+.2f", v);
    (*xmp)[key] = std::string(text);
  };
  if (t.has_relative_altitude) put("Xmp.drone-dji.RelativeAltitude", t.relative_altitude_m);
  if (t.has_altitude && t.has_relative_altitude) put("Xmp.drone-dji.AbsoluteAltitude", t.alt_m);
  if (t.has_gimbal) {
    put("Xmp.drone-dji.GimbalYawDegree", t.gimbal_yaw_deg);
    put("Xmp.drone-dji.GimbalPitchDegree", t.gimbal_pitch_deg);
    put("Xmp.drone-dji.GimbalRollDegree", t.gimbal_roll_deg);
  }
  if (t.has_flight_yaw) put("Xmp.drone-dji.FlightYawDegree", t.flight_yaw_deg);
}

void ReadDjiXmp(const Exiv2::XmpData& xmp, PhotoTags* t) {
  RegisterDjiNamespace();  // an XmpKey with an unknown prefix throws
  const double rel = XmpNumber(xmp, "Xmp.drone-dji.RelativeAltitude");
  t->has_relative_altitude = std::isfinite(rel);
  if (t->has_relative_altitude) t->relative_altitude_m = rel;
  const double yaw = XmpNumber(xmp, "Xmp.drone-dji.GimbalYawDegree");
  const double pitch = XmpNumber(xmp, "Xmp.drone-dji.GimbalPitchDegree");
  const double roll = XmpNumber(xmp, "Xmp.drone-dji.GimbalRollDegree");
  t->has_gimbal = std::isfinite(yaw) && std::isfinite(pitch);
  if (t->has_gimbal) {
    t->gimbal_yaw_deg = yaw;
    t->gimbal_pitch_deg = pitch;
    t->gimbal_roll_deg = std::isfinite(roll) ? roll : 0.0;
  }
  const double flight = XmpNumber(xmp, "Xmp.drone-dji.FlightYawDegree");
  t->has_flight_yaw = std::isfinite(flight);
  if (t->has_flight_yaw) t->flight_yaw_deg = flight;
  const double vx = XmpNumber(xmp, "Xmp.drone-dji.FlightXSpeed");
  const double vy = XmpNumber(xmp, "Xmp.drone-dji.FlightYSpeed");
  const double vz = XmpNumber(xmp, "Xmp.drone-dji.FlightZSpeed");
  t->has_speed = std::isfinite(vx) && std::isfinite(vy) && std::isfinite(vz);
  if (t->has_speed) t->speed_mps = std::sqrt(vx * vx + vy * vy + vz * vz);
}

// senseFly's eBee writes its height above take-off and its ground speed.
void ReadSenseflyXmp(const Exiv2::XmpData& xmp, PhotoTags* t) {
  static const bool once = [] {
    Exiv2::XmpProperties::registerNs(kSenseflyXmpNamespace, "sensefly");
    return true;
  }();
  (void)once;
  const double height = XmpNumber(xmp, "Xmp.sensefly.Height");
  if (!t->has_relative_altitude && std::isfinite(height)) {
    t->has_relative_altitude = true;
    t->relative_altitude_m = height;
  }
  const double speed = XmpNumber(xmp, "Xmp.sensefly.GroundSpeed");
  if (!t->has_speed && std::isfinite(speed) && speed >= 0) {
    t->has_speed = true;
    t->speed_mps = speed;
  }
}

// Millimetres per unit of FocalPlaneResolutionUnit: 2 inch (also the
// default), 3 cm, 4 mm, 5 micrometre.
double FocalPlaneUnitMm(long unit) {
  switch (unit) {
    case 3: return 10.0;
    case 4: return 1.0;
    case 5: return 0.001;
    default: return 25.4;
  }
}

double ToDouble(const Exiv2::Value& v) {
  if (v.count() < 1) return NAN;  // a tag with no value (exiv2 would throw)
  const Exiv2::Rational r = v.toRational(0);
  return r.second == 0 ? NAN : static_cast<double>(r.first) / r.second;
}

}  // namespace

std::vector<unsigned char> WithExif(const std::vector<unsigned char>& jpeg,
                                    const PhotoTags& t) {
  std::lock_guard<std::mutex> lock(ExivMutex());
  try {
    auto image = Exiv2::ImageFactory::open(jpeg.data(), static_cast<long>(jpeg.size()));
    Exiv2::ExifData exif;
    exif["Exif.Image.Make"] = t.make;
    exif["Exif.Image.Model"] = t.model;
    exif["Exif.Image.Software"] = "fleetmap";
    if (!t.description.empty()) exif["Exif.Image.ImageDescription"] = t.description;
    if (!t.date_time.empty()) {
      exif["Exif.Image.DateTime"] = t.date_time;
      exif["Exif.Photo.DateTimeOriginal"] = t.date_time;
    }
    exif["Exif.Photo.FocalLength"] = Exiv2::URationalValue(
        Exiv2::URational(static_cast<uint32_t>(std::lround(t.focal_length_mm * 100)), 100));
    if (t.focal_length_35mm > 0) {
      exif["Exif.Photo.FocalLengthIn35mmFilm"] =
          static_cast<uint16_t>(std::lround(t.focal_length_35mm));
    }
    exif["Exif.Photo.PixelXDimension"] = static_cast<uint32_t>(t.width_px);
    exif["Exif.Photo.PixelYDimension"] = static_cast<uint32_t>(t.height_px);
    if (t.sensor_width_mm > 0) {
      // Pixels per centimetre on the sensor: with the focal length this
      // gives the focal length in pixels, as photogrammetry tools expect.
      const double sensor_h = t.sensor_height_mm > 0 ? t.sensor_height_mm
                                                     : t.sensor_width_mm * t.height_px / t.width_px;
      Exiv2::URationalValue xres, yres;
      xres.read(Rational(t.width_px / (t.sensor_width_mm / 10.0), 1000));
      yres.read(Rational(t.height_px / (sensor_h / 10.0), 1000));
      exif["Exif.Photo.FocalPlaneXResolution"] = xres;
      exif["Exif.Photo.FocalPlaneYResolution"] = yres;
      exif["Exif.Photo.FocalPlaneResolutionUnit"] = static_cast<uint16_t>(3);  // cm
    }
    if (t.orientation != 1) exif["Exif.Image.Orientation"] = static_cast<uint16_t>(t.orientation);
    if (t.has_gps) {
      Exiv2::DataValue version(Exiv2::unsignedByte);
      version.read("2 3 0 0");
      exif["Exif.GPSInfo.GPSVersionID"] = version;
      exif["Exif.GPSInfo.GPSLatitudeRef"] = t.lat_deg >= 0 ? "N" : "S";
      Exiv2::URationalValue lat, lon, alt;
      lat.read(Dms(t.lat_deg));
      lon.read(Dms(t.lon_deg));
      alt.read(Rational(std::fabs(t.alt_m), 1000));
      exif["Exif.GPSInfo.GPSLatitude"] = lat;
      exif["Exif.GPSInfo.GPSLongitudeRef"] = t.lon_deg >= 0 ? "E" : "W";
      exif["Exif.GPSInfo.GPSLongitude"] = lon;
      if (t.has_altitude) {
        Exiv2::DataValue alt_ref(Exiv2::unsignedByte);
        alt_ref.read(t.alt_m >= 0 ? "0" : "1");
        exif["Exif.GPSInfo.GPSAltitudeRef"] = alt_ref;
        exif["Exif.GPSInfo.GPSAltitude"] = alt;
      }
      exif["Exif.GPSInfo.GPSMapDatum"] = "WGS-84";
    }
    if (t.has_heading) {
      exif["Exif.GPSInfo.GPSImgDirectionRef"] = "T";
      Exiv2::URationalValue dir;
      dir.read(Rational(std::fmod(std::fmod(t.heading_deg, 360.0) + 360.0, 360.0), 100));
      exif["Exif.GPSInfo.GPSImgDirection"] = dir;
    }
    image->setExifData(exif);
    if (t.has_relative_altitude || t.has_gimbal || t.has_flight_yaw) {
      Exiv2::XmpData xmp;
      WriteDjiXmp(t, &xmp);
      image->setXmpData(xmp);
    }
    image->writeMetadata();
    Exiv2::BasicIo& io = image->io();
    io.seek(0, Exiv2::BasicIo::beg);
    std::vector<unsigned char> out(io.size());
    io.read(out.data(), static_cast<long>(out.size()));
    return out;
  } catch (const Exiv2::Error& e) {
    throw Error(ErrorSource::kIo, std::string("cannot write EXIF tags: ") + e.what(), ExitCode::kStageFailed);
  }
}

std::optional<PhotoTags> ReadPhotoTags(const std::filesystem::path& path, std::string* why) {
  std::lock_guard<std::mutex> lock(ExivMutex());
  // A broken photo is reported once, by name, as skipped; exiv2's own
  // warnings about each bad entry would bury that.
  Exiv2::LogMsg::setLevel(Exiv2::LogMsg::mute);
  try {
    auto image = Exiv2::ImageFactory::open(path.string());
    image->readMetadata();
    const Exiv2::ExifData& exif = image->exifData();
    PhotoTags t;
    t.width_px = t.data_width_px = image->pixelWidth();
    t.height_px = t.data_height_px = image->pixelHeight();
    auto find = [&](const char* key) -> const Exiv2::Exifdatum* {
      auto it = exif.findKey(Exiv2::ExifKey(key));
      return it == exif.end() ? nullptr : &*it;
    };
    if (auto* d = find("Exif.Image.Make")) t.make = d->toString();
    if (auto* d = find("Exif.Image.Model")) t.model = d->toString();
    if (auto* d = find("Exif.Image.ImageDescription")) t.description = d->toString();
    if (auto* d = find("Exif.Photo.DateTimeOriginal")) t.date_time = d->toString();
    if (auto* d = find("Exif.Photo.FocalLength")) t.focal_length_mm = ToDouble(d->value());
    if (auto* d = find("Exif.Photo.FocalLengthIn35mmFilm")) t.focal_length_35mm = d->count() ? d->toFloat() : 0.0;
    if (auto* dx = find("Exif.Photo.PixelXDimension")) t.width_px = static_cast<int>(AsInt(*dx));
    if (auto* dy = find("Exif.Photo.PixelYDimension")) t.height_px = static_cast<int>(AsInt(*dy));
    const auto* fpx = find("Exif.Photo.FocalPlaneXResolution");
    const auto* fpy = find("Exif.Photo.FocalPlaneYResolution");
    const auto* unit = find("Exif.Photo.FocalPlaneResolutionUnit");
    const double unit_mm = FocalPlaneUnitMm(unit ? AsInt(*unit) : 2);
    if (auto* o = find("Exif.Image.Orientation")) {
      const long v = AsInt(*o);
      t.orientation = v >= 1 && v <= 8 ? static_cast<int>(v) : 1;
    }
    if (fpx && t.width_px > 0) {
      const double per_unit = ToDouble(fpx->value());
      if (per_unit > 0) t.sensor_width_mm = t.width_px / per_unit * unit_mm;
    }
    if (fpy && t.height_px > 0) {
      const double per_unit = ToDouble(fpy->value());
      if (per_unit > 0) t.sensor_height_mm = t.height_px / per_unit * unit_mm;
    }
    const auto* lat = find("Exif.GPSInfo.GPSLatitude");
    const auto* lon = find("Exif.GPSInfo.GPSLongitude");
    if (lat && lon) {
      t.lat_deg = FromDms(lat->value());
      t.lon_deg = FromDms(lon->value());
      t.lat_deg *= HemisphereSign(find("Exif.GPSInfo.GPSLatitudeRef"), "GPSLatitudeRef", 'N', 'S',
                                  &t.gps_reference_problem);
      t.lon_deg *= HemisphereSign(find("Exif.GPSInfo.GPSLongitudeRef"), "GPSLongitudeRef", 'E', 'W',
                                  &t.gps_reference_problem);
      if (auto* a = find("Exif.GPSInfo.GPSAltitude")) {
        t.alt_m = ToDouble(a->value());
        if (auto* r = find("Exif.GPSInfo.GPSAltitudeRef"); r && AsInt(*r) == 1) t.alt_m *= -1;
        t.has_altitude = std::isfinite(t.alt_m);
      }
      t.has_gps = std::isfinite(t.lat_deg) && std::isfinite(t.lon_deg) &&
                  std::fabs(t.lat_deg) <= 90 && std::fabs(t.lon_deg) <= 180;
      if (!std::isfinite(t.alt_m)) t.alt_m = 0.0;
    }
    ReadDjiXmp(image->xmpData(), &t);
    ReadSenseflyXmp(image->xmpData(), &t);
    if (auto* d = find("Exif.Photo.ExposureTime")) {
      const double s = ToDouble(d->value());
      if (std::isfinite(s) && s > 0 && s < 60) t.exposure_time_s = s;
    }
    if (auto* d = find("Exif.GPSInfo.GPSImgDirection")) {
      t.heading_deg = ToDouble(d->value());
      t.has_heading = std::isfinite(t.heading_deg);
    }
    return t;
  } catch (const std::exception& e) {
    // Exiv2::Error, and std::out_of_range from a malformed tag (fuzzed).
    if (why) *why = path.string() + ": " + e.what();
    return std::nullopt;
  }
}

}  // namespace fleetmap::imaging
