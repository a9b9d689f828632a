#pragma once
#include <string>

#include "mission/geo_frame.h"
#include "planning/survey/photo_coverage.h"

namespace fleetmap::planning {

/// The target cells as GeoJSON polygons (WGS84), each with its `cell` name,
/// `status` (covered, weak, missed) and, for a weak one, `why`; with
/// `gaps_only`, the weak and missed cells alone.
std::string CheckedCellsGeoJson(const Grid& grid, const CellCheck& check,
                                const mission::GeoFrame& frame, bool gaps_only);

/// The weak and missed cells as KML, one folder each, for Google Earth or
/// a ground station's map.
std::string GapsKml(const Grid& grid, const CellCheck& check, const mission::GeoFrame& frame);

/// "covered", "weak", "missed"; "" for a cell that is not a target.
const char* ToString(CellCover cover);

}  // namespace fleetmap::planning
