#pragma once
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fleetmap::reports {

/// The page's sections for `fleetmap check`: what it found against the
/// plan, the strips' overlaps, the flagged photos with their previews and
/// the reasons, the capture points without a photo, and the re-fly plan.
void CheckSections(const nlohmann::json& check,
                   const std::map<std::string, std::string>& thumbnails_png_base64,
                   std::ostringstream& h);

}  // namespace fleetmap::reports
