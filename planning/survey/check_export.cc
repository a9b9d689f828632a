#include "planning/survey/check_export.h"

#include <sstream>

#include "core/json_text.h"
#include "planning/survey/plan_export.h"

namespace fleetmap::planning {

const char* ToString(CellCover cover) {
  switch (cover) {
    case CellCover::kCovered: return "covered";
    case CellCover::kWeak: return "weak";
    case CellCover::kMissed: return "missed";
    case CellCover::kNotTarget: break;
  }
  return "";
}

std::string CheckedCellsGeoJson(const Grid& grid, const CellCheck& check,
                                const mission::GeoFrame& frame, bool gaps_only) {
  nlohmann::json features = nlohmann::json::array();
  for (size_t i = 0; i < check.cover.size(); ++i) {
    const CellCover c = check.cover[i];
    if (c == CellCover::kNotTarget || (gaps_only && c == CellCover::kCovered)) continue;
    nlohmann::json props = {{"cell", grid.CellName(static_cast<int>(i))}, {"status", ToString(c)}};
    const auto why = check.why_weak.find(static_cast<int>(i));
    if (why != check.why_weak.end()) props["why"] = why->second;
    features.push_back({{"type", "Feature"},
                        {"properties", props},
                        {"geometry",
                         {{"type", "Polygon"},
                          {"coordinates", {GeoJsonRing(grid.Corners(static_cast<int>(i)), frame)}}}}});
  }
  return JsonText({{"type", "FeatureCollection"},
                   {"name", gaps_only ? "gaps" : "cells"},
                   {"features", features}},
                  1) +
         "\n";
}

std::string GapsKml(const Grid& grid, const CellCheck& check, const mission::GeoFrame& frame) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n<name>fleetmap check: gaps</name>\n"
    << "<Style id=\"missed\"><LineStyle><color>ff0000ff</color></LineStyle>"
       "<PolyStyle><color>800000ff</color></PolyStyle></Style>\n"
    << "<Style id=\"weak\"><LineStyle><color>ff00a5ff</color></LineStyle>"
       "<PolyStyle><color>8000a5ff</color></PolyStyle></Style>\n";
  for (CellCover kind : {CellCover::kMissed, CellCover::kWeak}) {
    s << "<Folder><name>" << ToString(kind) << "</name>\n";
    for (int i : kind == CellCover::kMissed ? check.missed : check.weak) {
      s << "<Placemark><name>" << grid.CellName(i) << "</name><styleUrl>#" << ToString(kind)
        << "</styleUrl><Polygon><outerBoundaryIs><LinearRing><coordinates>"
        << KmlCoordinates(grid.Corners(i), frame, mission::kOuterWinding)
        << "</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>\n";
    }
    s << "</Folder>\n";
  }
  s << "</Document>\n</kml>\n";
  return s.str();
}

}  // namespace fleetmap::planning
