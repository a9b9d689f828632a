#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace fleetmap {

/// `j` as JSON text (`indent` as nlohmann's dump). Names come from users'
/// files and folders and may hold bytes that are not UTF-8: such a byte
/// becomes U+FFFD instead of an exception, so no writer can fail on a name.
inline std::string JsonText(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace fleetmap
