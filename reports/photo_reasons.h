#pragma once
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fleetmap::reports {

/// A page section listing photos and why each is there: `heading` with the
/// count, then a table of each entry's `photo` and `reason`.
void PhotoReasonsSection(const std::string& heading, const nlohmann::json& photos,
                         std::ostringstream& h);

}  // namespace fleetmap::reports
