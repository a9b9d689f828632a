#pragma once
#include <ostream>

#include "pipeline/config/config.h"

namespace fleetmap::pipeline {

/// Prints what `fleetmap validate` shows: field area, UTM zone and EPSG code,
/// bounding box, and each vehicle with platform, altitude, footprint and GSD.
void PrintMissionSummary(const Config& config, std::ostream& out);

}  // namespace fleetmap::pipeline
