#pragma once
// The data a report page draws from: the `const FLEETMAP = {...};` object.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

namespace fleetmap::testing_util {

inline nlohmann::json ReportPageData(const std::string& page) {
  const std::string key = "const FLEETMAP = ";
  const size_t start = page.find(key);
  if (start == std::string::npos) {
    ADD_FAILURE() << "no FLEETMAP data in the page";
    return nlohmann::json::object();
  }
  const size_t end = page.find(";</script>", start);
  std::string text = page.substr(start + key.size(), end - start - key.size());
  // The page escapes "</" as "<\/" inside its <script>; JSON reads it back.
  return nlohmann::json::parse(text);
}

}  // namespace fleetmap::testing_util
