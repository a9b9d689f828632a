#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mission/field.h"
#include "mission/geo_frame.h"
#include "mission/vehicle.h"

namespace fleetmap::mission {

/// Everything about a survey that is not an algorithm option: where, with
/// what, and the seed that makes every stage deterministic.
struct Mission {
  std::string name;
  std::filesystem::path source;  ///< the mission.yaml it came from
  std::uint64_t seed = 1;
  GeoFrame frame = GeoFrame::ForZone(30, true);
  Field field;
  std::vector<Vehicle> fleet;
  /// "belmonte" when the mission is the seed's field 1 (its Tables II,
  /// VII, VIII and A.1 are then shown beside fleetmap's figures); empty
  /// for any other field.
  std::string paper_reference;

  /// The vehicle with this id, or nullptr.
  const Vehicle* FindVehicle(const std::string& id) const {
    for (const Vehicle& v : fleet) {
      if (v.id == id) return &v;
    }
    return nullptr;
  }
};

}  // namespace fleetmap::mission
