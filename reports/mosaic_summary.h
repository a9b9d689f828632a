#pragma once
#include <nlohmann/json.hpp>

#include "imaging/mosaic/mosaic.h"

namespace fleetmap::reports {

/// summary.json `mosaic` and OUT/map/quality.json: registration, accuracy
/// (checkpoints against the surveyed markers, seams), coverage. The same
/// photos give the same bytes: wall-clock times are left to MosaicTimingJson.
nlohmann::json MosaicSummary(const imaging::MosaicReport& report);

/// timing.json `mosaic`'s steps, in wall-clock seconds, and the photo
/// cache's decodes and peak size.
nlohmann::json MosaicTimingJson(const imaging::MosaicTiming& timing);

}  // namespace fleetmap::reports
