#pragma once
#include <filesystem>
#include <ostream>

#include "pipeline/config.h"
#include "planning/negotiation.h"

namespace fleetmap::pipeline {

/// `fleetmap plan`: negotiates the partition and writes OUT/plan/ and
/// OUT/summary.json. Throws fleetmap::Error when no usable partition exists;
/// then nothing is written.
planning::NegotiationResult RunPlanStage(const Config& config,
                                         const std::filesystem::path& out,
                                         std::ostream& log);

}  // namespace fleetmap::pipeline
