#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace fleetmap::reports {

/// OUT/report/partition.csv: vehicle,area_m2,share,capacity_m2,participated.
std::string PartitionCsv(const nlohmann::json& summary);
/// OUT/report/paths.csv: vehicle,planner,altitude_m,cells,turns,revisits,
/// path_length_m,flight_time_s,waypoints.
std::string PathsCsv(const nlohmann::json& summary);
/// OUT/report/mosaic_quality.csv: key,value for every scalar of `mosaic`
/// (nested keys joined with '.').
std::string MosaicQualityCsv(const nlohmann::json& summary);
/// OUT/report/timing.csv: stage,time_s,peak_memory_mb, a row for each of
/// `stages` that `timing` holds, in their order.
std::string TimingCsv(const nlohmann::json& timing, const std::vector<std::string>& stages);

}  // namespace fleetmap::reports
