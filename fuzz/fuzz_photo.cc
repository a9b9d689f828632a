// libFuzzer target: reading an input photo as `fleetmap mosaic` does (EXIF
// through exiv2, the truncation check, the reduced and the full decode
// through OpenCV, geotag and focal length checks). Any input must give a
// Photo or a reason; a crash, a sanitizer report or an exception is a bug.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "fuzz/fuzz_input.h"
#include "imaging/mosaic/photo_set.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The first byte picks the extension, the rest is the file.
  if (size < 1) return 0;
  static const char* kExt[] = {".jpg", ".png", ".tif"};
  const std::filesystem::path path =
      fleetmap::fuzz::WriteInput(std::string("photo") + kExt[data[0] % 3], data + 1, size - 1);
  std::string why;
  fleetmap::imaging::Geotag tag;
  const auto photo = fleetmap::imaging::ReadPhoto(path, std::nullopt, std::nullopt, 0.0, &tag, &why);
  if (photo) {
    const cv::Mat full = cv::imread(path.string(), cv::IMREAD_COLOR);
    (void)full;
  }
  std::filesystem::remove(path);
  return 0;
}
