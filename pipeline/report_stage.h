#pragma once
#include <filesystem>
#include <ostream>

#include "pipeline/config.h"

namespace fleetmap::pipeline {

/// Writes OUT/report/index.html from what earlier stages left in OUT/
/// (summary.json, plan/, flight/, images/cameras.csv, map/mosaic.tif), with
/// Leaflet and Chart.js inlined from Debian's libjs-leaflet and
/// libjs-chart.js so that the page works offline. Throws fleetmap::Error
/// naming what is missing.
void RunReportStage(const Config& config, const std::filesystem::path& out, std::ostream& log);

}  // namespace fleetmap::pipeline
