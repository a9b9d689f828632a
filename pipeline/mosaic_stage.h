#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "imaging/mosaic/mosaic.h"
#include "pipeline/config/config.h"

namespace fleetmap::pipeline {

/// What the mosaic stage produced.
struct MosaicOutcome {
  nlohmann::json summary;  ///< summary.json `mosaic`, also OUT/map/quality.json
  nlohmann::json timing;   ///< timing.json `mosaic`'s steps
};

/// Stitches the photos of `inputs` into OUT/map/mosaic.tif and writes
/// OUT/map/quality.json. Photos that cannot
/// be used are skipped with a warning; fewer than two usable photos, or a
/// map that cannot be written, is an Error and OUT/map is left as it was.
/// `digest` identifies what the map is made from (Config::digest, or the
/// photo folder's for `mosaic --images`).
MosaicOutcome RunMosaicStage(const imaging::MosaicInputs& inputs,
                             const imaging::MosaicOptions& options,
                             const std::filesystem::path& out, const std::string& digest,
                             std::ostream& log);

/// The photo folder's own name ("images" for OpenDroneMap's layout gives
/// its parent's: the project), for titles.
std::string FolderName(const std::filesystem::path& images);

/// The inputs of `mosaic --images DIR`: the photos in DIR, and OpenDroneMap's
/// gcp_list.txt and geo.txt (and fleetmap's truth/markers.csv) in DIR or,
/// when DIR is a project's images/, beside it.
imaging::MosaicInputs ImagesMosaicInputs(const std::filesystem::path& images);

/// The inputs of a mission's own photos (OUT/images from `fleetmap
/// capture`): its GCPs and markers, its camera, the field as clip and
/// coverage area.
imaging::MosaicInputs MissionMosaicInputs(const Config& config, const std::filesystem::path& out);

}  // namespace fleetmap::pipeline
