#pragma once
// The winding of the polygons fleetmap writes, checked as RFC 7946 §3.1.6
// and KML ask: outer rings counter-clockwise, holes clockwise.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fleetmap::testing_util {

/// Shoelace area of a ring of [lon, lat] positions, in square degrees:
/// positive when it runs counter-clockwise.
inline double LonLatSignedArea(const std::vector<std::pair<double, double>>& ring) {
  double twice = 0.0;
  for (size_t i = 0; i < ring.size(); ++i) {
    const auto& a = ring[i];
    const auto& b = ring[(i + 1) % ring.size()];
    twice += (a.first - ring[0].first) * (b.second - ring[0].second) -
             (b.first - ring[0].first) * (a.second - ring[0].second);
  }
  return 0.5 * twice;
}

inline std::vector<std::pair<double, double>> LonLatRing(const nlohmann::json& ring) {
  std::vector<std::pair<double, double>> out;
  for (const nlohmann::json& p : ring) out.push_back({p[0].get<double>(), p[1].get<double>()});
  return out;
}

/// Fails for each ring of a GeoJSON polygon (rings as [[lon, lat], ...])
/// that runs the wrong way; returns the rings checked.
inline int ExpectRightHandedRings(const nlohmann::json& polygon, const std::string& what) {
  int checked = 0;
  for (size_t r = 0; r < polygon.size(); ++r) {
    const double a = LonLatSignedArea(LonLatRing(polygon[r]));
    if (r == 0) {
      EXPECT_GT(a, 0.0) << what << ": an outer ring runs clockwise";
    } else {
      EXPECT_LT(a, 0.0) << what << ": hole " << r << " runs counter-clockwise";
    }
    ++checked;
  }
  return checked;
}

/// Every Polygon and MultiPolygon of a FeatureCollection; returns the rings
/// checked.
inline int ExpectRightHanded(const nlohmann::json& collection, const std::string& what) {
  int checked = 0;
  for (const nlohmann::json& f : collection.value("features", nlohmann::json::array())) {
    const nlohmann::json& g = f["geometry"];
    if (!g.is_object()) continue;
    if (g["type"] == "Polygon") checked += ExpectRightHandedRings(g["coordinates"], what);
    if (g["type"] == "MultiPolygon") {
      for (const nlohmann::json& p : g["coordinates"]) checked += ExpectRightHandedRings(p, what);
    }
  }
  return checked;
}

}  // namespace fleetmap::testing_util
