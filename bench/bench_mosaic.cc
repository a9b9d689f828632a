// Mosaic benchmark (issue 7): fleetmap's mosaic against OpenCV's
// cv::Stitcher (SCANS mode) on the same photos, in the same run, each in a
// child process so that its peak memory is its own; and fleetmap against
// the floor of decoding every photo once at the resolution it uses.
//
//   bench_mosaic SOURCE_DIR [SUBSET [REAL_DIR]]
//
// Makes the Belmonte photos (plan, simulate, capture without truth.tif),
// then mosaics a subset of SUBSET photos (default 60, the first by name)
// and the whole set with both. The stitcher matches all pairs, so on the
// whole set it takes minutes and over 5 GB. Then real photos, as
// `mosaic --images --band-order NGB`: the nine Seneca photos shipped in
// tests/data/seneca, and every photo of REAL_DIR when given (all of
// OpenDroneMap's Seneca set, for one).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/stitching.hpp>
#include <sstream>

#include "bench/bench_table.h"
#include "imaging/mosaic/mosaic.h"
#include "pipeline/capture_stage.h"
#include "pipeline/config/config.h"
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
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".jpg" || ext == ".jpeg") out.push_back(e.path());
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
  const imaging::MosaicInputs project = pipeline::ImagesMosaicInputs(images);
  in.images = images;
  in.gcp_file = project.gcp_file;
  in.geo_file = project.geo_file;
  in.markers_file = project.markers_file;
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

// A folder of real photos, as `fleetmap mosaic --images DIR --band-order NGB`.
int ChildImages(const fs::path& images, const fs::path& out) {
  const imaging::MosaicInputs in = pipeline::ImagesMosaicInputs(images);
  imaging::MosaicOptions o;
  o.band_order = imaging::BandOrder::kNgb;
  std::ostringstream log;
  const nlohmann::json q = pipeline::RunMosaicStage(in, o, out, "bench", log).summary;
  std::printf("%d/%d placed, largest block %d of %d, seams %s px, EPSG %d\n",
              q["photos_registered"].get<int>(), q["photos_input"].get<int>(),
              q["largest_component"].get<int>(), q["components"].get<int>(),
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

void Row(const std::string& name, const Run& r) {
  std::printf("%-32s %8.2f %10.0f  %s%s\n", name.c_str(), r.seconds, r.peak_mb,
              r.ok ? "" : "FAILED: ", r.note.c_str());
}

// fleetmap (`child` ARGS, in a child) against cv::Stitcher on the photos of
// `images`, printed and as a row of the summary table.
Run Compare(const std::string& self, const std::string& label, const std::vector<std::string>& child,
            const fs::path& images, const fs::path& work) {
  const Run f = InChild(self, child);
  Row("fleetmap, " + label, f);
  const Run st = InChild(self, {"child-stitcher", images.string(), work.string()});
  Row("cv::Stitcher SCANS, " + label, st);
  if (f.ok && st.ok) {
    std::printf("fleetmap is %.1f x faster with %.0f %% of the stitcher's peak memory\n",
                st.seconds / f.seconds, 100.0 * f.peak_mb / st.peak_mb);
  }
  bench::TableRow("mosaic", label + ", vs cv::Stitcher",
                  bench::Format("%.2f s, %.0f MB; %s", f.seconds, f.peak_mb, f.note.c_str()),
                  bench::Format("cv::Stitcher SCANS: %.2f s, %.0f MB; %s", st.seconds, st.peak_mb,
                                st.ok ? st.note.c_str() : "failed"),
                  bench::Format("%.2f x faster, %.2f x the memory", st.seconds / f.seconds,
                                f.peak_mb / st.peak_mb));
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "child-fleetmap") {
    return ChildFleetmap(argv[2], argv[3], argv[4]);
  }
  if (argc == 4 && std::string(argv[1]) == "child-stitcher") return ChildStitcher(argv[2], argv[3]);
  if (argc == 4 && std::string(argv[1]) == "child-images") return ChildImages(argv[2], argv[3]);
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
  // OpenDroneMap's project files and the markers, as ImagesMosaicInputs finds them.
  for (const char* side : {"geo.txt", "gcp_list.txt", "truth/markers.csv"}) {
    fs::create_directories((sub / side).parent_path());
    fs::copy_file(work / side, sub / side);
  }

  std::printf("\n%-32s %8s %10s  %s\n", "run", "time_s", "peak_MB", "result");
  Compare(self, std::to_string(some.size()) + " Belmonte photos",
          {"child-fleetmap", source, sub.string(), (work / "fleetmap_subset").string()}, sub, work);
  // The whole set, as the issue asks: the stitcher matches every pair, so
  // this is minutes and gigabytes.
  const Run f_all = Compare(self, "all " + std::to_string(all.size()) + " Belmonte photos",
                            {"child-fleetmap", source, (work / "images").string(),
                             (work / "fleetmap_all").string()},
                            work / "images", work);
  // Real photos: the Seneca photos shipped for the tests, then REAL_DIR.
  std::vector<fs::path> real = {fs::path(source) / "tests/data/seneca/images"};
  if (argc > 3) real.push_back(fs::absolute(argv[3]));
  for (size_t k = 0; k < real.size(); ++k) {
    const std::string label = std::to_string(Jpegs(real[k]).size()) + " real photos (" +
                              real[k].parent_path().filename().string() + ")";
    const fs::path out = work / ("real_" + std::to_string(k));
    Compare(self, label, {"child-images", real[k].string(), out.string()}, real[k], work);
  }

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
