// Mosaic benchmark (issue 7): fleetmap's mosaic against OpenCV's
// cv::Stitcher (SCANS mode) on the same photos, in the same run, each in a
// child process so that its peak memory is its own; and fleetmap against
// the floor of decoding every photo once at the resolution it uses.
//
//   bench_mosaic SOURCE_DIR [SUBSET]
//
// Makes the Belmonte photos (plan, simulate, capture without truth.tif),
// then mosaics a subset of SUBSET photos (default 60, the first by name)
// and the whole set with both. The stitcher matches all pairs, so on the
// whole set it takes minutes and over 5 GB.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/stitching.hpp>
#include <sstream>

#include "bench/bench_table.h"
#include "imaging/mosaic.h"
#include "pipeline/capture_stage.h"
#include "pipeline/config.h"
#include "pipeline/mosaic_stage.h"
#include "pipeline/plan_stage.h"
#include "pipeline/simulate_stage.h"

using namespace fleetmap;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Run {
  bool ok = false;
  double seconds = 0;
  double peak_mb = 0;
  std::string note;
};

// Runs this program again as `bench_mosaic MODE ARGS...` in a fresh
// process (a forked copy would inherit OpenCV's thread pool in a broken
// state); measures its wall time and peak resident memory. The child's
// last line of output is the result.
Run InChild(const std::string& self, const std::vector<std::string>& args) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const auto t0 = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    dup2(fd[1], STDOUT_FILENO);
    std::vector<char*> argv{const_cast<char*>(self.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(self.c_str(), argv.data());
    _exit(127);
  }
  close(fd[1]);
  std::string msg;
  char buf[4096];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) > 0;) msg.append(buf, n);
  close(fd[0]);
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  Run r;
  r.seconds = Since(t0);
  r.peak_mb = usage.ru_maxrss / 1024.0;
  while (!msg.empty() && msg.back() == '\n') msg.pop_back();
  const size_t nl = msg.rfind('\n');
  const std::string last = nl == std::string::npos ? msg : msg.substr(nl + 1);
  r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && !last.empty();
  r.note = last.empty() ? "child failed" : last;
  return r;
}

std::vector<fs::path> Jpegs(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".jpg") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

double DecodeAll(const std::vector<fs::path>& files, int threads) {
  cv::setNumThreads(threads);
  const auto t0 = Clock::now();
  cv::parallel_for_(cv::Range(0, static_cast<int>(files.size())), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) cv::imread(files[i].string(), cv::IMREAD_COLOR);
  });
  const double s = Since(t0);
  cv::setNumThreads(-1);
  return s;
}

int ChildFleetmap(const std::string& source, const fs::path& images, const fs::path& out) {
  pipeline::Config config = pipeline::LoadConfig(source + "/datasets/belmonte/mission.yaml");
  imaging::MosaicInputs in = pipeline::MissionMosaicInputs(config, out);
  in.images = images;
  in.gcp_file = images / "gcp_list.txt";
  in.markers_file = images / "markers.csv";
  std::ostringstream log;
  const pipeline::MosaicOutcome m = pipeline::RunMosaicStage(in, config.mosaic, out, config.digest, log);
  const nlohmann::json& q = m.summary;
  const nlohmann::json& t = m.timing;
  std::printf("%d/%d registered, %d component(s), checkpoints %s m RMS (%s GSD), seams %s px "
              "RMS, EPSG:%d COG; features %s s, matching %s s, bundle %s s, map %s s, COG %s s\n",
              q["photos_registered"].get<int>(), q["photos_usable"].get<int>(),
              q["components"].get<int>(),
              q.contains("checkpoints") ? q["checkpoints"]["rms"].dump().c_str() : "-",
              q.contains("checkpoints") ? q["checkpoints"]["rms_gsd"].dump().c_str() : "-",
              q["seam_misalignment_px"]["rms"].dump().c_str(), q["epsg"].get<int>(),
              t["features_s"].dump().c_str(), t["matching_s"].dump().c_str(),
              t["bundle_s"].dump().c_str(), t["compose_s"].dump().c_str(),
              t["cog_s"].dump().c_str());
  // The last line is the table's: short.
  std::printf("%d/%d placed, %d block(s), checkpoints %s m, seams %s px, EPSG %d\n",
              q["photos_registered"].get<int>(), q["photos_usable"].get<int>(),
              q["components"].get<int>(),
              q.contains("checkpoints") ? q["checkpoints"]["rms"].dump().c_str() : "-",
              q["seam_misalignment_px"]["rms"].dump().c_str(), q["epsg"].get<int>());
  return 0;
}

int ChildStitcher(const fs::path& images, const fs::path& out) {
  std::vector<cv::Mat> photos;
  for (const fs::path& f : Jpegs(images)) photos.push_back(cv::imread(f.string(), cv::IMREAD_COLOR));
  cv::Ptr<cv::Stitcher> s = cv::Stitcher::create(cv::Stitcher::SCANS);
  cv::Mat pano;
  const cv::Stitcher::Status status = s->stitch(photos, pano);
  if (status != cv::Stitcher::OK) {
    std::printf("failed with status %d\n", static_cast<int>(status));
    return 1;
  }
  cv::imwrite((out / "stitcher.jpg").string(), pano);
  std::printf("%zu of %zu photos used, %d x %d px JPEG, no georeference\n", s->component().size(),
              photos.size(), pano.cols, pano.rows);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "child-fleetmap") {
    return ChildFleetmap(argv[2], argv[3], argv[4]);
  }
  if (argc == 4 && std::string(argv[1]) == "child-stitcher") return ChildStitcher(argv[2], argv[3]);
  const std::string self = fs::canonical("/proc/self/exe").string();
  const std::string source = fs::absolute(argc > 1 ? argv[1] : ".").string();
  const int subset = argc > 2 ? std::atoi(argv[2]) : 60;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  pipeline::Config config = pipeline::LoadConfig(source + "/datasets/belmonte/mission.yaml");
  config.imaging.write_truth = false;
  const fs::path work = fs::temp_directory_path() / "fleetmap_bench_mosaic";
  fs::remove_all(work);
  std::ostringstream quiet;
  const auto t0 = Clock::now();
  const pipeline::PlanOutcome plan = pipeline::RunPlanStage(config, work, quiet);
  const pipeline::FlightOutcome flight = pipeline::RunSimulateStage(config, plan, work, quiet);
  pipeline::RunCaptureStage(config, plan, flight, work, quiet);
  const std::vector<fs::path> all = Jpegs(work / "images");
  std::printf("Belmonte photos: %zu of 1280 x 960 made in %.1f s\n", all.size(), Since(t0));

  // The subset: the first photos by name (one vehicle's first lines).
  const fs::path sub = work / "subset";
  fs::create_directories(sub);
  std::vector<fs::path> some(all.begin(), all.begin() + std::min<size_t>(subset, all.size()));
  for (const fs::path& f : some) fs::copy_file(f, sub / f.filename());
  for (const char* side : {"cameras.csv", "markers.csv", "gcp_list.txt"}) {
    fs::copy_file(work / "images" / side, sub / side);
  }

  std::printf("\n%-32s %8s %10s  %s\n", "run", "time_s", "peak_MB", "result");
  auto row = [](const char* name, const Run& r) {
    std::printf("%-32s %8.2f %10.0f  %s%s\n", name, r.seconds, r.peak_mb, r.ok ? "" : "FAILED: ",
                r.note.c_str());
  };
  const Run f_sub = InChild(self, {"child-fleetmap", source, sub.string(),
                                   (work / "fleetmap_subset").string()});
  row(("fleetmap, " + std::to_string(some.size()) + " photos").c_str(), f_sub);
  const Run s_sub = InChild(self, {"child-stitcher", sub.string(), work.string()});
  row(("cv::Stitcher SCANS, " + std::to_string(some.size()) + " photos").c_str(), s_sub);
  if (f_sub.ok && s_sub.ok) {
    std::printf("fleetmap is %.1f x faster with %.0f %% of the stitcher's peak memory\n",
                s_sub.seconds / f_sub.seconds, 100.0 * f_sub.peak_mb / s_sub.peak_mb);
  }
  bench::TableRow("mosaic", bench::Format("%zu Belmonte photos, vs cv::Stitcher", some.size()),
                  bench::Format("%.2f s, %.0f MB, %.1f photos/s; %s", f_sub.seconds, f_sub.peak_mb,
                                some.size() / f_sub.seconds, f_sub.note.c_str()),
                  bench::Format("cv::Stitcher SCANS: %.2f s, %.0f MB; %s", s_sub.seconds,
                                s_sub.peak_mb, s_sub.ok ? s_sub.note.c_str() : "failed"),
                  bench::Format("%.2f x faster, %.2f x the memory", s_sub.seconds / f_sub.seconds,
                                f_sub.peak_mb / s_sub.peak_mb));
  const Run f_all = InChild(self, {"child-fleetmap", source, (work / "images").string(),
                                   (work / "fleetmap_all").string()});
  row(("fleetmap, all " + std::to_string(all.size()) + " photos").c_str(), f_all);
  // The whole set, as the issue asks: the stitcher matches every pair, so
  // this is minutes and gigabytes.
  const Run s_all = InChild(self, {"child-stitcher", (work / "images").string(), work.string()});
  row(("cv::Stitcher SCANS, all " + std::to_string(all.size()) + " photos").c_str(), s_all);
  if (f_all.ok && s_all.ok) {
    std::printf("fleetmap is %.1f x faster with %.0f %% of the stitcher's peak memory\n",
                s_all.seconds / f_all.seconds, 100.0 * f_all.peak_mb / s_all.peak_mb);
  }
  bench::TableRow("mosaic", bench::Format("all %zu Belmonte photos, vs cv::Stitcher", all.size()),
                  bench::Format("%.2f s, %.0f MB", f_all.seconds, f_all.peak_mb),
                  bench::Format("cv::Stitcher SCANS: %.2f s, %.0f MB; %s", s_all.seconds,
                                s_all.peak_mb, s_all.ok ? s_all.note.c_str() : "failed"),
                  bench::Format("%.2f x faster, %.2f x the memory", s_all.seconds / f_all.seconds,
                                f_all.peak_mb / s_all.peak_mb));

  const double floor1 = DecodeAll(all, 1);
  const double floor_n = DecodeAll(all, -1);
  std::printf("\ndecoding every photo once at full size: %.2f s on 1 thread, %.2f s on %d\n",
              floor1, floor_n, cv::getNumThreads());
  if (f_all.ok) {
    std::printf("fleetmap's whole mosaic / that floor: %.1f x (1 thread), %.1f x (all threads)\n",
                f_all.seconds / floor1, f_all.seconds / floor_n);
  }
  bench::TableRow("mosaic", bench::Format("all %zu Belmonte photos, vs decoding", all.size()),
                  bench::Format("%.2f s, %.0f MB, %.1f photos/s; %s", f_all.seconds, f_all.peak_mb,
                                all.size() / f_all.seconds, f_all.note.c_str()),
                  bench::Format("decoding each photo once: %.2f s (%d threads)", floor_n,
                                cv::getNumThreads()),
                  bench::Format("%.1f x the decode floor", f_all.seconds / floor_n));
  fs::remove_all(work);
  return 0;
}
