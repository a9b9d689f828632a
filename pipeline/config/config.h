#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "control_sim/simulation_options.h"
#include "imaging/imaging_options.h"
#include "mission/mission.h"
#include "planning/coverage/coverage.h"
#include "planning/coverage/grid_options.h"
#include "planning/negotiation/negotiation_options.h"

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
  /// Fingerprint of the mission file, its field file and the fleetmap
  /// version: what OUT records each stage folder as made from.
  std::string digest;
  /// The files this mission reads (the mission file, its field file): the
  /// output folder may hold none of them.
  std::vector<std::filesystem::path> inputs;
  /// What the file asks that fleetmap does differently (overlapping no-fly
  /// zones flown round as one), for `warning:` lines.
  std::vector<std::string> warnings;
  /// `allow_partial: true`: a fleet that cannot cover the whole field flies
  /// what it can (QoS then reported as flown); otherwise planning fails.
  bool allow_partial = false;
  /// Line of each simulation.abort_at_s key, for messages after planning.
  std::map<std::string, int> abort_at_lines;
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
