#pragma once
#include <filesystem>

#include "control_sim/simulation_options.h"
#include "imaging/imaging_options.h"
#include "mission/mission.h"
#include "planning/coverage.h"
#include "planning/grid_options.h"
#include "planning/negotiation_options.h"

namespace fleetmap::pipeline {

/// A fully validated mission.yaml: the mission plus every stage's options.
struct Config {
  mission::Mission mission;
  planning::GridOptions grid;
  planning::CoverageOptions coverage;
  planning::NegotiationOptions negotiation;
  control_sim::SimulationOptions simulation;
  imaging::CaptureOptions imaging;
  imaging::MosaicOptions mosaic;
};

/// Reads and validates a mission file. Throws ConfigError listing every
/// problem (file, line, key path, what was expected), or fleetmap::Error when
/// the file cannot be read.
Config LoadConfig(const std::filesystem::path& path);

/// Same, from YAML text; `file_name` is used in the messages and relative
/// field files are resolved against `base_dir`.
Config LoadConfigFromString(const std::string& yaml,
                            const std::string& file_name,
                            const std::filesystem::path& base_dir);

}  // namespace fleetmap::pipeline
