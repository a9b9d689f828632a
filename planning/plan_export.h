#pragma once
#include <string>

#include "mission/geo_frame.h"
#include "planning/negotiation.h"

namespace fleetmap::planning {

/// The partition as RFC 7946 GeoJSON (WGS84, 7 decimals ~ 1 cm): one feature
/// per vehicle with `vehicle`, `area_m2`, `share` and, when it is out,
/// `note`.
std::string PartitionGeoJson(const NegotiationResult& result,
                             const mission::GeoFrame& frame);

}  // namespace fleetmap::planning
