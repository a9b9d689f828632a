// Writes the photo fuzzer's seed corpus into the folder given: small
// images as fleetmap captures them (JPEG with full EXIF GPS), with only a
// 35 mm focal length, without tags, truncated, and as PNG and TIFF. Each
// file's first byte picks the extension in fuzz_photo.cc.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "imaging/exif_tags.h"
#include "tests/support/small_photo.h"

namespace {

void Write(const std::filesystem::path& path, char ext, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.put(ext);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 1;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  const cv::Mat img = fleetmap::testing_util::SmallImage();
  const std::vector<unsigned char> jpeg = fleetmap::testing_util::SmallJpeg();
  std::vector<unsigned char> png, tif;
  cv::imencode(".png", img, png);
  cv::imencode(".tif", img, tif);
  const fleetmap::imaging::PhotoTags tags = fleetmap::testing_util::SmallPhotoTags();
  Write(dir / "tagged.jpg", 0, fleetmap::imaging::WithExif(jpeg, tags));
  fleetmap::imaging::PhotoTags only35 = tags;
  only35.sensor_width_mm = only35.sensor_height_mm = 0;
  only35.focal_length_mm = 0;
  only35.focal_length_35mm = 26;
  only35.has_heading = false;
  Write(dir / "only_35mm.jpg", 0, fleetmap::imaging::WithExif(jpeg, only35));
  Write(dir / "untagged.jpg", 0, jpeg);
  std::vector<unsigned char> cut = fleetmap::imaging::WithExif(jpeg, tags);
  cut.resize(cut.size() * 2 / 3);
  Write(dir / "truncated.jpg", 0, cut);
  Write(dir / "small.png", 1, png);
  Write(dir / "small.tif", 2, tif);
  return 0;
}
