// Synthetic photo benchmark: 200 photos of 1280 x 960 over Belmonte at
// 20-30 m (issue 6 target: under 10 s on 2 cores), with the cost of each
// step of one photo, and the ground-truth raster's throughput.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "bench/bench_table.h"
#include "imaging/capture/capture.h"
#include "imaging/exif_tags.h"
#include "imaging/capture/photo_effects.h"
#include "imaging/capture/truth_raster.h"
#include "pipeline/config/config.h"

using namespace fleetmap;
using Clock = std::chrono::steady_clock;

namespace {
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

int main(int argc, char** argv) {
  const std::string source = argc > 1 ? argv[1] : ".";
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const pipeline::Config config =
      pipeline::LoadConfig(source + "/datasets/belmonte/mission.yaml");
  const mission::Mission& m = config.mission;
  auto t0 = Clock::now();
  const imaging::GroundTruth truth(m.field, config.imaging, m.seed, 30.0);
  std::printf("ground truth model (layout, textures, markers): %.3f s\n", Since(t0));

  // 200 shots on a lawn-mower pattern over the field, 20 and 30 m.
  std::vector<imaging::Shot> shots;
  const mission::Box b = m.field.Bounds();
  cv::RNG rng(7);
  for (int i = 0; static_cast<int>(shots.size()) < 200; ++i) {
    imaging::Shot s;
    s.vehicle = i % 2 ? "hb30" : "hb20";
    s.index = static_cast<int>(shots.size()) / 2;
    s.camera = m.fleet[0].camera;
    const int row = (i / 20) % 10, col = i % 20;
    s.true_utm = mission::Utm(b.min.x() + (col + 0.5) / 20 * b.WidthM(),
                              b.min.y() + (row + 0.5) / 10 * (b.max.y() - b.min.y()));
    s.true_height_m = i % 2 ? 30.0 : 20.0;
    s.true_rpy = Eigen::Vector3d(rng.gaussian(0.03), rng.gaussian(0.03), rng.uniform(-3.1, 3.1));
    s.true_velocity = Eigen::Vector3d(rng.gaussian(0.3), rng.gaussian(0.3), 0);
    s.measured_utm = s.true_utm + mission::Utm(rng.gaussian(1.5), rng.gaussian(1.5));
    s.measured_height_m = s.true_height_m + rng.gaussian(0.3);
    s.measured_rpy = s.true_rpy;
    shots.push_back(s);
  }
  // One photo, step by step.
  const imaging::CameraModel model(shots[0].camera, config.imaging.distortion_k1,
                                   config.imaging.distortion_k2);
  cv::setNumThreads(1);
  const imaging::CameraPose pose = imaging::NadirCameraPose(
      Eigen::Vector3d(shots[0].true_utm.x(), shots[0].true_utm.y(), 20.0), shots[0].true_rpy);
  cv::Mat world, image;
  const int reps = 5;
  t0 = Clock::now();
  for (int r = 0; r < reps; ++r) model.GroundPoints(pose, truth.origin(), &world);
  const double t_rays = Since(t0) / reps;
  t0 = Clock::now();
  for (int r = 0; r < reps; ++r) truth.Sample(world, 20.0 / model.fx(), &image);
  const double t_sample = Since(t0) / reps;
  t0 = Clock::now();
  for (int r = 0; r < reps; ++r) {
    cv::Mat copy = image.clone();
    imaging::ApplyCameraEffects(config.imaging, imaging::DrawVariation(config.imaging, r),
                                cv::Vec2d(1.5, 0.5), &copy);
  }
  const double t_effects = Since(t0) / reps;
  std::vector<unsigned char> jpeg;
  t0 = Clock::now();
  for (int r = 0; r < reps; ++r) cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
  const double t_jpeg = Since(t0) / reps;
  imaging::PhotoTags tags;
  tags.has_gps = true;
  tags.has_altitude = true;
  t0 = Clock::now();
  for (int r = 0; r < reps; ++r) imaging::WithExif(jpeg, tags);
  const double t_exif = Since(t0) / reps;
  std::printf("one photo on one core: rays %.1f ms, ground sampling %.1f ms, camera effects "
              "%.1f ms, JPEG %.1f ms, EXIF %.1f ms\n",
              1e3 * t_rays, 1e3 * t_sample, 1e3 * t_effects, 1e3 * t_jpeg, 1e3 * t_exif);

  cv::setNumThreads(-1);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "fleetmap_bench_capture";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  t0 = Clock::now();
  const imaging::CaptureReport report =
      imaging::WritePhotos(truth, shots, config.imaging, m.frame, 0.0, m.seed, dir);
  const double total = Since(t0);
  std::printf("%d photos of %d x %d written with EXIF in %.2f s on %d threads "
              "(%.1f photos/s, %.1f MiB)\n",
              report.photos, shots[0].camera.width_px, shots[0].camera.height_px, total,
              cv::getNumThreads(), report.photos / total, report.bytes / 1048576.0);
  // The floor: encoding as many finished images as JPEG, nothing else.
  t0 = Clock::now();
  cv::parallel_for_(cv::Range(0, report.photos), [&](const cv::Range& r) {
    std::vector<unsigned char> out;
    for (int i = r.start; i < r.end; ++i) cv::imencode(".jpg", image, out, {cv::IMWRITE_JPEG_QUALITY, 90});
  });
  const double encode = Since(t0);
  std::printf("JPEG-encoding %d finished photos alone: %.2f s\n", report.photos, encode);
  bench::TableRow("capture", bench::Format("%d photos of %d x %d with EXIF", report.photos,
                                           shots[0].camera.width_px, shots[0].camera.height_px),
                  bench::Format("%.1f photos/s (%.2f s)", report.photos / total, total),
                  bench::Format("JPEG encoding alone: %.1f photos/s", report.photos / encode),
                  bench::Format("%.1f x the encoding time", total / encode));

  // Truth raster throughput: a 100 m x 100 m block at 1 cm.
  t0 = Clock::now();
  cv::Mat block;
  truth.SampleWindow(100.0, 150.0, 0.01, 10000, 1000, &block);
  const double t_block = Since(t0);
  std::printf("truth sampling at 1 cm: %.1f Mpx/s on %d threads\n", 10.0 / t_block,
              cv::getNumThreads());
  std::filesystem::remove_all(dir);
  return 0;
}
