#include "pipeline/cli.h"

#include <CLI/CLI.hpp>
#include <cpl_error.h>
#include <sys/resource.h>
#include <chrono>
#include <algorithm>
#include <fstream>

#include "core/digest.h"
#include "core/error.h"
#include "pipeline/output_root.h"
#include "core/text_format.h"
#include "core/version.h"
#include "pipeline/config/config.h"
#include "pipeline/capture_stage.h"
#include "pipeline/mission_summary.h"
#include "pipeline/mosaic_stage.h"
#include "pipeline/plan_stage.h"
#include "pipeline/report_stage.h"
#include "pipeline/run_stages.h"
#include "pipeline/simulate_stage.h"
#include "core/output_files.h"
#include "reports/rounding.h"
#include "reports/summary_json.h"

namespace fleetmap::pipeline {
namespace {

// What `mosaic --images` makes its map from: the photo folder and the
// options, by this fleetmap.
std::string ImagesDigest(const std::filesystem::path& images, const imaging::MosaicOptions& o) {
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::weakly_canonical(images, ec);
  return DigestHex("--images\0" + (ec ? images : abs).string() + '\0' + std::to_string(o.gsd_m) +
                   '\0' + std::to_string(o.max_features) + '\0' +
                   std::to_string(o.sensor_width_mm) + '\0' + o.band_order + '\0' + kVersion);
}

// The photo folder's own name ("images" for ODM's layout gives its
// parent's: the project).
std::string FolderName(const std::filesystem::path& images) {
  std::error_code ec;
  std::filesystem::path abs = std::filesystem::weakly_canonical(images, ec);
  if (ec) abs = images;
  if (abs.filename().empty()) abs = abs.parent_path();
  if (abs.filename() == "images" && abs.has_parent_path()) abs = abs.parent_path();
  return Printable(abs.filename().string(), 80);
}

// `mosaic --images` into a folder that holds a mission's stages would leave
// a map beside another mission's plan and photos.
void RefuseMissionOutputs(const std::filesystem::path& out, const std::string& digest) {
  for (const std::vector<std::string>& outputs : StageOutputs()) {
    for (const std::string& entry : outputs) {
      if (entry == "map" || HoldsNoFiles(out / entry) ||
          StateOf(out, entry, digest) == EntryState::kAbsent) {
        continue;
      }
      throw Error("output", (out / entry).string() +
                                ": this folder holds a mission's outputs; give mosaic --images an "
                                "output folder of its own");
    }
  }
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
  // GDAL's own messages would repeat, less clearly, the errors fleetmap
  // reports with GDAL's last message in them.
  CPLSetErrorHandler(CPLQuietErrorHandler);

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
  imaging::MosaicOptions images_options;  // mosaic --images: no mission file to hold them
  CLI::App* mosaic = nullptr;
  CLI::App* run_cmd = nullptr;
  CLI::App* report_cmd = nullptr;
  for (const Stage& s : stages) {
    CLI::App* c = app.add_subcommand(s.name, s.help);
    CLI::Option* m = c->add_option("mission", mission_path, "mission.yaml");
    if (std::string(s.name) == "mosaic") {
      mosaic = c;
      CLI::Option* images = c->add_option(
          "--images", images_dir, "a folder of geotagged photos to mosaic instead of a mission's");
      c->add_option("--gsd-m", images_options.gsd_m,
                                 "with --images: the map's resolution, m (default: the photos' "
                                 "median GSD)")
                       ->check(CLI::Range(0.001, 10.0))
                       ->needs(images);
      c->add_option("--max-features", images_options.max_features,
                                      "with --images: features per photo")
                            ->check(CLI::Range(100, 100000))
                            ->capture_default_str()
                            ->needs(images);
      c->add_option("--sensor-width-mm", images_options.sensor_width_mm,
                    "with --images: the sensor's width, mm, for photos whose EXIF gives a focal "
                    "length but no sensor size (a camera not in fleetmap's table)")
          ->check(CLI::Range(0.5, 100.0))
          ->needs(images);
      c->add_option("--band-order", images_options.band_order,
                    "with --images: which band is which, for the vegetation index: RGB (VARI), "
                    "NGB, RGN or NRG (NDVI)")
          ->check(CLI::IsMember({"RGB", "NGB", "RGN", "NRG"}))
          ->capture_default_str()
          ->needs(images);
      c->add_option("--ground", images_options.ground,
                    "with --images: what the map is orthorectified onto: auto (the surface "
                    "fitted to the tie points when it fits them better than a plane), plane or "
                    "surface")
          ->check(CLI::IsMember({"auto", "plane", "surface"}))
          ->capture_default_str()
          ->needs(images);
      c->add_option("--cache-mb", images_options.cache_mb,
                    "with --images: the decoded photos kept in memory while the map is "
                    "composed, MB")
          ->check(CLI::Range(16.0, 1e6))
          ->capture_default_str()
          ->needs(images);
      c->add_option("--compress", images_options.compress,
                    "with --images: the maps' compression: ZSTD, DEFLATE, LZW or NONE")
          ->check(CLI::IsMember({"ZSTD", "DEFLATE", "LZW", "NONE"}))
          ->capture_default_str()
          ->needs(images);
      c->footer("Either MISSION.yaml (its photos, made by earlier stages as needed) or --images.");
    } else {
      m->required();
    }
    c->add_option("-o,--out", out_dir, "output directory")
        ->capture_default_str();
    stage_commands.push_back(c);
    if (std::string(s.name) == "run") run_cmd = c;
    if (std::string(s.name) == "report") report_cmd = c;
  }
  std::string from_stage, only_stage;
  auto* from_opt = run_cmd->add_option("--from", from_stage,
                                       "rerun from this stage on, with the earlier stages' outputs in OUT");
  auto* only_opt = run_cmd->add_option("--only", only_stage, "rerun only this stage");
  const std::vector<std::string> names = StageNames();
  from_opt->check(CLI::IsMember(names));
  only_opt->check(CLI::IsMember(names));
  from_opt->excludes(only_opt);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints help/version to the first stream, errors to the second.
    return app.exit(e, out, err) == 0 ? 0 : 1;
  }

  try {
    if (validate->parsed()) {
      Config config = LoadConfig(mission_path);
      for (const std::string& w : config.warnings) out << "warning: " << w << "\n";
      PrintMissionSummary(config, out);
      out << "ok: " << mission_path << " is valid\n";
      return 0;
    }
    if (mosaic->parsed() && !images_dir.empty()) {
      if (!mission_path.empty()) {
        err << "fleetmap mosaic: give MISSION.yaml or --images, not both\n";
        return 1;
      }
      const imaging::MosaicInputs inputs = ImagesMosaicInputs(images_dir);
      ClaimOutputFolder(out_dir,
                        {inputs.images, inputs.gcp_file, inputs.geo_file, inputs.markers_file});
      const std::string digest = ImagesDigest(inputs.images, images_options);
      RefuseMissionOutputs(out_dir, digest);
      MarkReplaced(out_dir, StageIndex("mosaic"), StageIndex("report"), digest);
      nlohmann::json summary;
      nlohmann::json timing = {{"mosaic", TimeStage([&] {
                                  MosaicOutcome m =
                                      RunMosaicStage(inputs, images_options, out_dir, digest, out);
                                  summary["mosaic"] = m.summary;
                                  return m.timing;
                                })}};
      WriteSummaryAndTiming(out_dir, summary, timing, digest);
      timing["report"] = TimeStage([&] {
        RunMapReport(out_dir, digest, FolderName(inputs.images), out);
        return nlohmann::json();
      });
      WriteSummaryAndTiming(out_dir, summary, timing, digest);
      out << "mosaic: map in " << out_dir << "/map/mosaic.tif, report in " << out_dir
          << "/report/index.html\n";
      return 0;
    }
    if (mosaic->parsed() && mission_path.empty()) {
      err << "fleetmap mosaic: give MISSION.yaml or --images DIR\n";
      return 1;
    }
    for (CLI::App* c : stage_commands) {
      if (!c->parsed()) continue;
      Config config = LoadConfig(mission_path);  // bad input first
      for (const std::string& w : config.warnings) out << "warning: " << w << "\n";
      const std::filesystem::path out_path(out_dir);
      ClaimOutputFolder(out_path, config.inputs);  // before minutes of work, not after
      const std::string stage = c->get_name();
      int first = 0, last = StageIndex(stage);
      if (c == run_cmd) {
        last = StageIndex("report");
        if (!only_stage.empty()) first = last = StageIndex(only_stage);
        if (!from_stage.empty()) first = StageIndex(from_stage);
      } else if (c == mosaic && std::filesystem::exists(out_path / "geo.txt") &&
                 StateOf(out_path, "images", config.digest) == EntryState::kCurrent) {
        // The photos of this very mission are there from an earlier run:
        // map them again.
        out << "mosaic: using the photos in " << (out_path / "images").string()
            << " (made from this mission file; fleetmap capture makes new ones)\n";
        first = StageIndex("mosaic");
      } else if (c == report_cmd) {
        RunReportStage(config, out_dir, out);
        return 0;
      }
      RunStages(config, first, last, out_path, out);
      out << stage << ": outputs in " << out_dir << ", summary in " << out_dir
          << "/summary.json\n";
      return 0;
    }
  } catch (const Error& e) {
    err << "error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder that vanished or cannot be read mid-run: one line, as any
    // other I/O failure.
    err << "error: io: " << Printable(e.what(), 400) << "\n";
    return 3;
  } catch (const std::bad_alloc&) {
    err << "error: out of memory; use a coarser grid or map (grid.max_cells, mosaic.gsd_m)\n";
    return 4;
  } catch (const std::exception& e) {
    err << "error: internal: " << Printable(e.what(), 400)
        << " (a fleetmap bug: please report it with the mission file)\n";
    return 4;
  } catch (...) {
    err << "error: internal: an unknown exception (a fleetmap bug: please report it)\n";
    return 4;
  }
  return 1;
}

}  // namespace fleetmap::pipeline
