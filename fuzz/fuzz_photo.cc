// libFuzzer target: reading an input photo as `fleetmap mosaic` does (EXIF
// through exiv2, the truncation check, the reduced and the full decode
// through OpenCV, geotag and focal length checks). Any input must give a
// Photo or a reason; a crash, a sanitizer report or an exception is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "imaging/photo_set.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("fleetmap_fuzz_photo_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  // The first byte picks the extension, the rest is the file.
  if (size < 1) return 0;
  static const char* kExt[] = {".jpg", ".png", ".tif"};
  const std::filesystem::path path = dir / (std::string("photo") + kExt[data[0] % 3]);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  std::string why;
  fleetmap::imaging::Geotag tag;
  const auto photo = fleetmap::imaging::ReadPhoto(path, std::nullopt, std::nullopt, &tag, &why);
  if (photo) {
    const cv::Mat full = cv::imread(path.string(), cv::IMREAD_COLOR);
    (void)full;
  }
  std::filesystem::remove(path);
  return 0;
}
