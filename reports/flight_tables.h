#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "control_sim/flight.h"
#include "control_sim/table_a1.h"
#include "mission/geo_frame.h"

namespace fleetmap::reports {

/// OUT/flight/<vehicle>.csv: the time series at log_rate_hz.
std::string FlightCsv(const control_sim::FlightLog& log, const mission::GeoFrame& frame);

/// OUT/flight/metrics.csv: one row per vehicle, the seed's Tables VII and
/// VIII with units in the column names.
std::string MetricsCsv(const control_sim::FleetFlight& fleet);

/// OUT/flight/table_a1.csv: `controller,attitude_rate_hz,speed_mps,pe_pct`,
/// PE to three decimals (seed Table A.1, as fleetmap flies it).
std::string TableA1Csv(const std::vector<control_sim::TableA1Row>& rows);
/// The rows of TableA1Csv's text as the report takes them:
/// [{controller, attitude_rate_hz, speed_mps, pe_pct}]; empty for no text.
/// A folder's file from before the rates (`controller,speed_mps,pe_pct`)
/// reads as 400 Hz.
nlohmann::json TableA1FromCsv(const std::string& csv);

/// summary.json `flight`: `vehicles[]` (id plus every metric) and
/// `min_separation_m`, `warnings`.
nlohmann::json FlightSummary(const control_sim::FleetFlight& fleet);

}  // namespace fleetmap::reports
