#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "control_sim/flight.h"
#include "mission/geo_frame.h"

namespace fleetmap::reports {

/// OUT/flight/<vehicle>.csv: the time series at log_rate_hz.
std::string FlightCsv(const control_sim::FlightLog& log, const mission::GeoFrame& frame);

/// OUT/flight/metrics.csv: one row per vehicle, the seed's Tables VII and
/// VIII with units in the column names.
std::string MetricsCsv(const control_sim::FleetFlight& fleet);

/// summary.json `flight`: `vehicles[]` (id plus every metric) and
/// `min_separation_m`, `warnings`.
nlohmann::json FlightSummary(const control_sim::FleetFlight& fleet);

}  // namespace fleetmap::reports
