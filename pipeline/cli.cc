#include "pipeline/cli.h"

#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <chrono>
#include <algorithm>
#include <fstream>

#include "mission/error.h"
#include "mission/version.h"
#include "pipeline/config.h"
#include "pipeline/capture_stage.h"
#include "pipeline/mission_summary.h"
#include "pipeline/mosaic_stage.h"
#include "pipeline/plan_stage.h"
#include "pipeline/report_stage.h"
#include "pipeline/simulate_stage.h"
#include "mission/output_files.h"
#include "reports/rounding.h"
#include "reports/summary_json.h"

namespace fleetmap::pipeline {
namespace {

// FNV-1a of the mission file and the version: photos made from the same
// file by the same fleetmap can be reused.
std::string MissionDigest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t h = 1469598103934665603ull;
  const std::string text = std::string(std::istreambuf_iterator<char>(in), {}) + kVersion;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

int RunCli(int argc, const char* const* argv, std::ostream& out,
           std::ostream& err) {
  CLI::App app{
      "fleetmap: plan, simulate and map crop-field surveys flown by a fleet "
      "of quadrotors",
      "fleetmap"};
  app.set_version_flag("--version", std::string("fleetmap ") + kVersion);
  app.require_subcommand(1);

  std::string mission_path;
  std::string out_dir = "out";

  CLI::App* validate = app.add_subcommand(
      "validate", "Check a mission file and print its summary");
  validate->add_option("mission", mission_path, "mission.yaml")->required();

  struct Stage {
    const char* name;
    const char* help;
  };
  const Stage stages[] = {
      {"plan", "Negotiate the partition and plan coverage paths"},
      {"simulate", "Fly every plan in simulation under wind"},
      {"capture", "Render the photos each vehicle takes"},
      {"mosaic", "Stitch the photos into a GeoTIFF field map"},
      {"report", "Write the HTML report and CSV tables"},
      {"run", "All stages, field to map"},
  };
  std::vector<CLI::App*> stage_commands;
  std::string images_dir;
  CLI::App* mosaic = nullptr;
  for (const Stage& s : stages) {
    CLI::App* c = app.add_subcommand(s.name, s.help);
    CLI::Option* m = c->add_option("mission", mission_path, "mission.yaml");
    if (std::string(s.name) == "mosaic") {
      mosaic = c;
      c->add_option("--images", images_dir,
                    "a folder of geotagged photos to mosaic instead of a mission's");
      c->footer("Either MISSION.yaml (its photos, made by earlier stages as needed) or --images.");
    } else {
      m->required();
    }
    c->add_option("-o,--out", out_dir, "output directory")
        ->capture_default_str();
    stage_commands.push_back(c);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints help/version to the first stream, errors to the second.
    return app.exit(e, out, err) == 0 ? 0 : 1;
  }

  try {
    if (validate->parsed()) {
      Config config = LoadConfig(mission_path);
      PrintMissionSummary(config, out);
      out << "ok: " << mission_path << " is valid\n";
      return 0;
    }
    if (mosaic->parsed() && !images_dir.empty()) {
      if (!mission_path.empty()) {
        err << "fleetmap mosaic: give MISSION.yaml or --images, not both\n";
        return 1;
      }
      imaging::MosaicInputs inputs;
      inputs.images = images_dir;
      inputs.gcp_file = std::filesystem::path(images_dir) / "gcp_list.txt";
      inputs.markers_file = std::filesystem::path(images_dir) / "markers.csv";
      const nlohmann::json summary = {{"mosaic", RunMosaicStage(inputs, imaging::MosaicOptions{},
                                                                 out_dir, out)}};
      WriteFileAtomic(std::filesystem::path(out_dir) / "summary.json", summary.dump(2) + "\n");
      out << "mosaic: map in " << out_dir << "/map/mosaic.tif\n";
      return 0;
    }
    if (mosaic->parsed() && mission_path.empty()) {
      err << "fleetmap mosaic: give MISSION.yaml or --images DIR\n";
      return 1;
    }
    for (CLI::App* c : stage_commands) {
      if (!c->parsed()) continue;
      Config config = LoadConfig(mission_path);  // bad input first
      const std::filesystem::path out_path(out_dir);
      const std::string digest = MissionDigest(mission_path);
      nlohmann::json earlier;
      try {
        std::ifstream in(out_path / "summary.json");
        if (in) earlier = nlohmann::json::parse(in);
      } catch (const nlohmann::json::exception&) {
        earlier = nlohmann::json();
      }
      if (c == mosaic && std::filesystem::exists(out_path / "images" / "cameras.csv") &&
          earlier.is_object() && earlier.value("/imaging/mission_digest"_json_pointer, "") == digest) {
        // The photos of this very mission are there from an earlier run:
        // map them again.
        out << "mosaic: using the photos in " << (out_path / "images").string()
            << " (made from this mission file; fleetmap capture makes new ones)\n";
        nlohmann::json summary = earlier;
        summary["mosaic"] = RunMosaicStage(MissionMosaicInputs(config, out_path), config.mosaic,
                                           out_path, out);
        WriteFileAtomic(out_path / "summary.json", summary.dump(2) + "\n");
        out << "mosaic: map in " << (out_path / "map" / "mosaic.tif").string() << "\n";
        return 0;
      }
      const std::string stage = c->get_name();
      const std::vector<std::string> order = {"plan", "simulate", "capture", "mosaic"};
      const auto last = std::find(order.begin(), order.end(), stage == "run" ? "mosaic" : stage);
      if (last != order.end()) {
        const int upto = static_cast<int>(last - order.begin());
        nlohmann::json summary = {{"mission", reports::MissionSummary(config.mission)}};
        nlohmann::json timing = nlohmann::json::object();
        // Each stage's wall time and the process's peak memory after it.
        auto timed = [&](const char* name, auto&& body) {
          const auto t0 = std::chrono::steady_clock::now();
          body();
          struct rusage usage {};
          getrusage(RUSAGE_SELF, &usage);
          timing[name] = {
              {"time_s", reports::Round(std::chrono::duration<double>(
                                            std::chrono::steady_clock::now() - t0)
                                            .count(),
                                        3)},
              {"peak_memory_mb", reports::Round(usage.ru_maxrss / 1024.0, 1)}};
        };
        PlanOutcome plan;
        FlightOutcome flight;
        CaptureOutcome capture;
        timed("plan", [&] { plan = RunPlanStage(config, out_dir, out); });
        summary["planning"] = plan.summary;
        if (upto >= 1) {
          timed("simulate", [&] { flight = RunSimulateStage(config, plan, out_dir, out); });
          summary["flight"] = flight.summary;
        }
        if (upto >= 2) {
          timed("capture", [&] { capture = RunCaptureStage(config, plan, flight, out_dir, out); });
          summary["imaging"] = capture.summary;
          summary["imaging"]["mission_digest"] = digest;
        }
        if (upto >= 3) {
          timed("mosaic", [&] {
            summary["mosaic"] =
                RunMosaicStage(MissionMosaicInputs(config, out_dir), config.mosaic, out_dir, out);
          });
        }
        summary["timing"] = timing;
        WriteFileAtomic(std::filesystem::path(out_dir) / "summary.json", summary.dump(2) + "\n");
        if (stage == "run") {
          timed("report", [&] { RunReportStage(config, out_dir, out); });
          summary["timing"] = timing;
          WriteFileAtomic(std::filesystem::path(out_dir) / "summary.json", summary.dump(2) + "\n");
        }
        out << stage << ": outputs in " << out_dir << ", summary in " << out_dir
            << "/summary.json\n";
        return 0;
      }
      if (stage == "report") {
        RunReportStage(config, out_dir, out);
        return 0;
      }
      err << "fleetmap " << c->get_name()
          << ": this stage is not built yet; nothing was written\n";
      return 5;
    }
  } catch (const Error& e) {
    err << "error: " << e.what() << "\n";
    return e.exit_code();
  }
  return 1;
}

}  // namespace fleetmap::pipeline
