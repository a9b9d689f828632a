#include "reports/flight_tables.h"

#include <cmath>

#include "core/text_format.h"
#include "reports/rounding.h"
#include <iomanip>
#include <numbers>
#include <sstream>

namespace fleetmap::reports {
namespace {

using nlohmann::json;

constexpr double kDeg = 180.0 / std::numbers::pi;

/// Metric name (with unit) and value, in table order.
std::vector<std::pair<std::string, double>> MetricColumns(const control_sim::VehicleMetrics& m) {
  return {{"position_error_pct", m.position_error_pct},
          {"position_error_estimate_pct", m.position_error_estimate_pct},
          {"position_error_mean_m", m.position_error_mean_m},
          {"position_error_rmse_m", m.position_error_rmse_m},
          {"position_error_max_m", m.position_error_max_m},
          {"altitude_error_pct", m.altitude_error_pct},
          {"height_error_abs_mean_pct", m.height_error_abs_mean_pct},
          {"altitude_error_rmse_m", m.altitude_error_rmse_m},
          {"altitude_error_max_m", m.altitude_error_max_m},
          {"mean_altitude_m", m.mean_altitude_m},
          {"mean_speed_mps", m.mean_speed_mps},
          {"wind_mean_mps", m.wind_mean_mps},
          {"wind_max_mps", m.wind_max_mps},
          {"effective_time_s", m.effective_time_s},
          {"hover_time_s", m.hover_time_s},
          {"coverage_time_s", m.coverage_time_s},
          {"airborne_time_s", m.airborne_time_s},
          {"setup_time_s", m.setup_time_s},
          {"grounded_time_s", m.grounded_time_s},
          {"mission_time_s", m.mission_time_s},
          {"elapsed_time_s", m.elapsed_time_s},
          {"path_length_m", m.path_length_m},
          {"battery_used_pct", m.battery_used_pct},
          {"energy_wh", m.energy_wh}};
}

// What happened, true or false, in the order of the CSV's last columns.
std::vector<std::pair<const char*, bool>> FlagColumns(const control_sim::VehicleMetrics& m) {
  return {{"returned_home", m.returned_home},
          {"aborted", m.aborted},
          {"critical_battery", m.critical_battery},
          {"forced_landing", m.forced_landing}};
}

}  // namespace

std::string FlightCsv(const control_sim::FlightLog& log, const mission::GeoFrame& frame) {
  std::ostringstream s;
  s << "time_s,phase,lat_deg,lon_deg,x_m,y_m,alt_m,ref_x_m,ref_y_m,ref_alt_m,error_m,speed_mps,"
       "roll_deg,pitch_deg,yaw_deg,wind_east_mps,wind_north_mps,wind_up_mps,battery_pct,"
       "power_w,sortie\n";
  s << std::fixed;
  for (const control_sim::LogRow& r : log.rows) {
    const mission::LatLon ll = frame.ToLatLon(log.origin + r.position.head<2>());
    s << std::setprecision(2) << r.t_s << "," << r.phase << "," << std::setprecision(7)
      << ll.lat_deg << "," << ll.lon_deg << "," << std::setprecision(3) << r.position.x() << ","
      << r.position.y() << "," << r.position.z() << "," << r.reference.x() << ","
      << r.reference.y() << "," << r.reference.z() << "," << r.error_m << "," << r.speed_mps
      << "," << std::setprecision(2) << r.rpy.x() * kDeg << "," << r.rpy.y() * kDeg << ","
      << r.rpy.z() * kDeg << "," << std::setprecision(3) << r.wind.x() << "," << r.wind.y()
      << "," << r.wind.z() << "," << std::setprecision(2) << r.battery_pct << ","
      << std::setprecision(1) << r.power_w << "," << r.sortie << "\n";
  }
  return s.str();
}

std::string MetricsCsv(const control_sim::FleetFlight& fleet) {
  std::ostringstream s;
  s << "vehicle,controller";
  if (!fleet.vehicles.empty()) {
    for (const auto& [name, value] : MetricColumns(fleet.vehicles[0].metrics)) s << "," << name;
  }
  s << ",photos,photos_planned,sorties";
  for (const auto& [name, value] : FlagColumns({})) s << "," << name;
  s << "\n";
  for (const control_sim::FlightLog& v : fleet.vehicles) {
    s << CsvField(v.vehicle) << "," << CsvField(v.controller);
    for (const auto& [name, value] : MetricColumns(v.metrics)) {
      s << "," << std::fixed << std::setprecision(3) << value;
    }
    s << "," << v.metrics.photos << "," << v.metrics.photos_planned << "," << v.metrics.sorties;
    for (const auto& [name, value] : FlagColumns(v.metrics)) s << "," << (value ? "true" : "false");
    s << "\n";
  }
  return s.str();
}

json FlightSummary(const control_sim::FleetFlight& fleet) {
  json vehicles = json::array();
  for (const control_sim::FlightLog& v : fleet.vehicles) {
    json j = {{"id", v.vehicle}, {"controller", v.controller}};
    for (const auto& [name, value] : MetricColumns(v.metrics)) j[name] = Round(value, 3);
    j["sortie_energy_wh"] = json::array();
    for (double wh : v.metrics.sortie_energy_wh) j["sortie_energy_wh"].push_back(Round(wh, 3));
    j["photos"] = v.metrics.photos;
    j["photos_planned"] = v.metrics.photos_planned;
    j["sorties"] = v.metrics.sorties;
    for (const auto& [name, value] : FlagColumns(v.metrics)) j[name] = value;
    vehicles.push_back(j);
  }
  return {{"vehicles", vehicles},
          {"min_separation_m", RoundOrNull(fleet.min_separation_m, 2)},
          {"no_fly_clearance_m", RoundOrNull(fleet.no_fly_clearance_m, 2)},
          {"separation_breaches", fleet.separation_breaches},
          {"errors", fleet.errors},
          {"warnings", fleet.warnings}};
}

std::string TableA1Csv(const std::vector<control_sim::TableA1Row>& rows) {
  std::ostringstream csv;
  csv << "controller,attitude_rate_hz,speed_mps,pe_pct\n";
  for (const control_sim::TableA1Row& r : rows) {
    csv << r.controller << "," << Fixed(r.attitude_rate_hz, 0) << "," << Fixed(r.speed_mps, 1)
        << "," << Fixed(Round(r.pe_pct, 3), 3) << "\n";
  }
  return csv.str();
}

json TableA1FromCsv(const std::string& csv) {
  json rows = json::array();
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  const bool with_rates = line.find("attitude_rate_hz") != std::string::npos;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
    if (f.size() != (with_rates ? 4u : 3u)) continue;
    const size_t k = with_rates ? 2 : 1;
    rows.push_back({{"controller", f[0]},
                    // A file from before the rates: the physics rate's rows.
                    {"attitude_rate_hz",
                     with_rates ? std::stod(f[1]) : control_sim::TableA1AttitudeRatesHz().front()},
                    {"speed_mps", std::stod(f[k])},
                    {"pe_pct", std::stod(f[k + 1])}});
  }
  return rows;
}

}  // namespace fleetmap::reports
