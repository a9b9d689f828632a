#include "pipeline/cli.h"

#include <CLI/CLI.hpp>
#include <cpl_error.h>

#include <filesystem>
#include <functional>
#include <new>

#include "core/digest.h"
#include "core/error.h"
#include "core/text_format.h"
#include "core/version.h"
#include "pipeline/check_command.h"
#include "pipeline/config/config.h"
#include "pipeline/interrupt.h"
#include "pipeline/mission_summary.h"
#include "pipeline/mosaic_stage.h"
#include "pipeline/option_flags.h"
#include "pipeline/output_root.h"
#include "pipeline/report_stage.h"
#include "pipeline/run_stages.h"
#include "pipeline/stage_table.h"

namespace fleetmap::pipeline {
namespace {

namespace fs = std::filesystem;

// What the command line asks for.
struct Request {
  std::string mission_path;
  std::string out_dir = "out";
  std::string images_dir;
  imaging::MosaicOptions images_options;  // mosaic --images: no mission file to hold them
  std::string from_stage, only_stage;
  CheckRequest check;
};

// The subcommands, once defined.
struct Commands {
  CLI::App* validate = nullptr;
  CLI::App* mosaic = nullptr;
  CLI::App* run = nullptr;
  CLI::App* report = nullptr;
  CLI::App* check = nullptr;
  std::vector<CLI::App*> missions;  ///< the stages' subcommands and run
};

// What `mosaic --images` makes its map from: the photo folder and the
// options, by this fleetmap.
std::string ImagesDigest(const fs::path& images, const imaging::MosaicOptions& o) {
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(images, ec);
  return DigestHex("--images\0" + (ec ? images : abs).string() + '\0' +
                   std::to_string(o.gsd_m.value_or(0.0)) + '\0' + std::to_string(o.max_features) +
                   '\0' + std::to_string(o.sensor_width_mm) + '\0' +
                   imaging::NameOf(o.band_order, imaging::BandOrderNames()) + '\0' + kVersion);
}

// The stages `mosaic --images` runs.
constexpr Stage kImagesFirst = Stage::kMosaic, kImagesLast = Stage::kReport;

// `mosaic --images` into a folder that holds a mission's stages would leave
// a map beside another mission's plan and photos; its own stages' outputs
// (an earlier map and report) it replaces.
void RefuseMissionOutputs(const fs::path& out, const std::string& digest) {
  for (const StageSpec& stage : Stages()) {
    if (stage.stage >= kImagesFirst && stage.stage <= kImagesLast) continue;
    for (const std::string& entry : stage.outputs) {
      if (HoldsNoFiles(out / entry) ||
          StateOf(out, entry, digest) == EntryState::kAbsent) {
        continue;
      }
      throw Error(ErrorSource::kOutput, (out / entry).string() +
                                ": this folder holds a mission's outputs; give mosaic --images an "
                                "output folder of its own");
    }
  }
}

// `mosaic --images DIR` and the map's options, from their schema.
void AddImagesOptions(CLI::App* c, Request* r) {
  CLI::Option* images = c->add_option(
      "--images", r->images_dir, "a folder of geotagged photos to mosaic instead of a mission's");
  for (const char* key : {"gsd_m", "features", "max_features", "sensor_width_mm", "band_order", "ground",
                          "exposure_model", "seams", "blend", "cache_mb", "compress"}) {
    AddOptionFlag(c, imaging::MosaicOptions::Schema(), key, &r->images_options, "with --images: ")
        ->needs(images);
  }
  c->footer("Either MISSION.yaml (its photos, made by earlier stages as needed) or --images.");
}

// A stage's subcommand (or run's): MISSION.yaml and -o OUT.
CLI::App* AddMissionCommand(CLI::App& app, const std::string& name, const std::string& help,
                            Request* r) {
  CLI::App* c = app.add_subcommand(name, help);
  CLI::Option* mission = c->add_option("mission", r->mission_path, "mission.yaml");
  if (name == "mosaic") {
    AddImagesOptions(c, r);
  } else {
    mission->required();
  }
  c->add_option("-o,--out", r->out_dir, "output directory")->capture_default_str();
  return c;
}

// `check [MISSION.yaml] --images DIR... -o OUT`.
CLI::App* AddCheckCommand(CLI::App& app, CheckRequest* r) {
  CLI::App* c = app.add_subcommand(
      "check", "Check a flight's photos (and, given the mission, its plan's coverage) in seconds");
  c->add_option("mission", r->mission_path, "mission.yaml whose plan the photos were flown to");
  c->add_option("--images", r->images, "a folder of the flight's photos (repeat for several)")
      ->required()
      ->expected(1, -1);
  c->add_option("-o,--out", r->out_dir, "output directory")->capture_default_str();
  c->add_option("--height-m", r->height_m,
                "the flight's height above the ground, when the photos and no mission say it")
      ->check(CLI::Range(1.0, 500.0));
  c->add_option("--vehicles", r->vehicles, "re-fly plans for these vehicles only")->expected(1, -1);
  c->footer("Exit 0 when the photos cover the plan (without a mission: none is flagged), " +
            std::to_string(static_cast<int>(ExitCode::kCheckFailed)) + " when they do not.");
  return c;
}

Commands DefineCommands(CLI::App& app, Request* r) {
  Commands c;
  c.validate = app.add_subcommand("validate", "Check a mission file and print its summary");
  c.validate->add_option("mission", r->mission_path, "mission.yaml")->required();
  for (const StageSpec& s : Stages()) {
    c.missions.push_back(AddMissionCommand(app, s.name, s.help, r));
    if (s.stage == Stage::kMosaic) c.mosaic = c.missions.back();
    if (s.stage == Stage::kReport) c.report = c.missions.back();
  }
  c.run = AddMissionCommand(app, "run", "All stages, field to map", r);
  c.check = AddCheckCommand(app, &r->check);
  c.missions.push_back(c.run);
  const std::vector<std::string> names = StageNames();
  CLI::Option* from = c.run->add_option(
      "--from", r->from_stage, "rerun from this stage on, with the earlier stages' outputs in OUT");
  CLI::Option* only = c.run->add_option("--only", r->only_stage, "rerun only this stage");
  from->check(CLI::IsMember(names));
  only->check(CLI::IsMember(names));
  from->excludes(only);
  return c;
}

int Validate(const Request& r, std::ostream& out) {
  Config config = LoadConfig(r.mission_path);
  for (const std::string& w : config.warnings) out << "warning: " << w << "\n";
  PrintMissionSummary(config, out);
  out << "ok: " << r.mission_path << " is valid\n";
  return 0;
}

// `mosaic --images DIR`: the map, then its report, with a summary after each.
int MosaicImages(const Request& r, std::ostream& out) {
  const imaging::MosaicInputs inputs = ImagesMosaicInputs(r.images_dir);
  const OutputLock lock = ClaimOutputFolder(
      r.out_dir, {inputs.images, inputs.gcp_file, inputs.geo_file, inputs.markers_file});
  const std::string digest = ImagesDigest(inputs.images, r.images_options);
  RefuseMissionOutputs(r.out_dir, digest);
  MarkReplaced(r.out_dir, kImagesFirst, kImagesLast, digest);
  SetInterruptStage("mosaic", "the same command maps the photos again");
  nlohmann::json summary;
  nlohmann::json timing = {{"mosaic", TimeStage([&] {
                              MosaicOutcome m = RunMosaicStage(inputs, r.images_options,
                                                               r.out_dir, digest, out);
                              summary["mosaic"] = m.summary;
                              return m.timing;
                            })}};
  WriteSummaryAndTiming(r.out_dir, summary, timing, digest);
  timing["report"] = TimeStage([&] {
    RunMapReport(r.out_dir, digest, FolderName(inputs.images), out);
    return nlohmann::json();
  });
  WriteSummaryAndTiming(r.out_dir, summary, timing, digest);
  out << "mosaic: map in " << r.out_dir << "/map/mosaic.tif, report in " << r.out_dir
      << "/report/index.html\n";
  return 0;
}

// The stages a mission command runs: its own and those before it; run's
// all, or from --from, or --only's; mosaic's from the photos of this very
// mission when an earlier run left them.
std::pair<Stage, Stage> StagesOf(const Request& r, const Commands& commands, CLI::App* c,
                                 const Config& config, std::ostream& out) {
  if (c == commands.run) {
    if (!r.only_stage.empty()) {
      const Stage only = FindStage(r.only_stage)->stage;
      return {only, only};
    }
    return {r.from_stage.empty() ? Stage::kPlan : FindStage(r.from_stage)->stage,
            Stage::kReport};
  }
  const Stage last = FindStage(c->get_name())->stage;
  const fs::path out_path(r.out_dir);
  if (c == commands.mosaic && fs::exists(out_path / "geo.txt") &&
      StateOf(out_path, "images", config.digest) == EntryState::kCurrent) {
    out << "mosaic: using the photos in " << (out_path / "images").string()
        << " (made from this mission file; fleetmap capture makes new ones)\n";
    return {Stage::kMosaic, last};
  }
  return {Stage::kPlan, last};
}

// The outputs are whole, but the flights they show must not be flown: a
// distinct exit code, so that a script does not send the plans on.
int UnsafeFlightExit(const nlohmann::json& summary, std::ostream& out) {
  const nlohmann::json errors =
      summary.value("flight", nlohmann::json::object()).value("errors", nlohmann::json::array());
  if (errors.empty()) return 0;
  out << "error: simulate: " << errors.size() << " safety rule(s) broken in the simulated "
      << "flights (the error lines above, summary.json flight.errors); do not fly these plans\n";
  return static_cast<int>(ExitCode::kUnsafeFlight);
}

int RunMission(const Request& r, const Commands& commands, CLI::App* c, std::ostream& out) {
  Config config = LoadConfig(r.mission_path);  // bad input first
  for (const std::string& w : config.warnings) out << "warning: " << w << "\n";
  const fs::path out_path(r.out_dir);
  // Before minutes of work, not after; the lock is held to the end.
  const OutputLock lock = ClaimOutputFolder(out_path, config.inputs);
  if (c == commands.report) {
    RunReportStage(config, r.out_dir, out);
    return 0;
  }
  const auto [first, last] = StagesOf(r, commands, c, config, out);
  const nlohmann::json summary = RunStages(config, first, last, out_path, out);
  out << c->get_name() << ": outputs in " << r.out_dir << ", summary in " << r.out_dir
      << "/summary.json\n";
  return UnsafeFlightExit(summary, out);
}

int Dispatch(const Request& r, const Commands& commands, std::ostream& out, std::ostream& err) {
  if (commands.validate->parsed()) return Validate(r, out);
  if (commands.check->parsed()) return RunCheck(r.check, out);
  if (commands.mosaic->parsed() && !r.images_dir.empty()) {
    if (!r.mission_path.empty()) {
      err << "fleetmap mosaic: give MISSION.yaml or --images, not both\n";
      return static_cast<int>(ExitCode::kUsage);
    }
    return MosaicImages(r, out);
  }
  if (commands.mosaic->parsed() && r.mission_path.empty()) {
    err << "fleetmap mosaic: give MISSION.yaml or --images DIR\n";
    return static_cast<int>(ExitCode::kUsage);
  }
  for (CLI::App* c : commands.missions) {
    if (c->parsed()) return RunMission(r, commands, c, out);
  }
  return static_cast<int>(ExitCode::kUsage);
}

// Runs `body`, turning every exception into one line on `err` and its exit
// code: fleetmap never ends on an uncaught exception.
int Guarded(const std::function<int()>& body, std::ostream& err) {
  try {
    return body();
  } catch (const Error& e) {
    err << "error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const fs::filesystem_error& e) {
    // A folder that vanished or cannot be read mid-run: one line, as any
    // other I/O failure.
    err << "error: io: " << Printable(e.what(), 400) << "\n";
    return static_cast<int>(ExitCode::kIo);
  } catch (const std::bad_alloc&) {
    err << "error: out of memory; use a coarser grid or map (grid.max_cells, mosaic.gsd_m)\n";
    return static_cast<int>(ExitCode::kStageFailed);
  } catch (const std::exception& e) {
    err << "error: internal: " << Printable(e.what(), 400)
        << " (a fleetmap bug: please report it with the mission file)\n";
    return static_cast<int>(ExitCode::kStageFailed);
  } catch (...) {
    err << "error: internal: an unknown exception (a fleetmap bug: please report it)\n";
    return static_cast<int>(ExitCode::kStageFailed);
  }
}

}  // namespace

int RunCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "fleetmap: plan, simulate and map crop-field surveys flown by a fleet "
      "of quadrotors",
      "fleetmap"};
  app.set_version_flag("--version", std::string("fleetmap ") + kVersion);
  app.add_flag_callback(
      "--list-stages",
      [&out] {
        out << StageListing();
        throw CLI::Success();
      },
      "Print each stage's name and its outputs in OUT, tab-separated (for workflows)");
  app.require_subcommand(1);
  // GDAL's own messages would repeat, less clearly, the errors fleetmap
  // reports with GDAL's last message in them.
  CPLSetErrorHandler(CPLQuietErrorHandler);
  Request request;
  const Commands commands = DefineCommands(app, &request);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints help/version to the first stream, errors to the second.
    return app.exit(e, out, err) == 0 ? 0 : static_cast<int>(ExitCode::kUsage);
  }
  return Guarded([&] { return Dispatch(request, commands, out, err); }, err);
}

}  // namespace fleetmap::pipeline
