#pragma once
#include <filesystem>
#include <ostream>

#include "pipeline/config/config.h"
#include "reports/html_report.h"

namespace fleetmap::pipeline {

/// Writes OUT/report/index.html from what earlier stages left in OUT/
/// (summary.json, plan/, flight/, truth/cameras.csv, map/mosaic.tif), with
/// Leaflet and Chart.js inlined from Debian's libjs-leaflet and
/// libjs-chart.js so that the page works offline. Throws fleetmap::Error
/// naming what is missing.
void RunReportStage(const Config& config, const std::filesystem::path& out, std::ostream& log);

/// `mosaic --images`'s OUT/report/index.html: the map and its vegetation
/// index on a Leaflet map, the map's quality, every photo not in it and
/// why, and timing; titled after `name` (the photo folder's). Needs
/// OUT/summary.json; `digest` is the map's.
void RunMapReport(const std::filesystem::path& out, const std::string& digest,
                  const std::string& name, std::ostream& log);

/// Standard base64 (RFC 4648), for data: URIs.
std::string Base64(const std::vector<unsigned char>& bytes);

/// Leaflet (its icons as data: URIs) and Chart.js from Debian's packages,
/// into the page's inputs; fleetmap::Error when they are not installed.
void LoadReportLibraries(reports::ReportInputs* in);

/// An RGBA GeoTIFF (a map, a preview) reduced for the page's map; none
/// when it cannot be read.
reports::Overlay ReadMapOverlay(const std::filesystem::path& tif);

}  // namespace fleetmap::pipeline
