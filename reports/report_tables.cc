#include "reports/report_tables.h"

#include "core/json_text.h"
#include "core/text_format.h"

#include <sstream>

namespace fleetmap::reports {
namespace {

using nlohmann::json;

std::string Cell(const json& j) {
  if (j.is_string()) return CsvField(j.get<std::string>());
  if (j.is_null()) return "";
  return JsonText(j);
}

// One CSV row per element of `rows`, the columns taken by name.
std::string Table(const json& rows, std::initializer_list<const char*> columns,
                  const char* first_header, const char* first_key) {
  std::ostringstream s;
  s << first_header;
  for (const char* c : columns) s << "," << c;
  s << "\n";
  for (const json& r : rows) {
    s << Cell(r.value(first_key, json()));
    for (const char* c : columns) s << "," << Cell(r.value(c, json()));
    s << "\n";
  }
  return s.str();
}

void Flatten(const json& j, const std::string& prefix, std::ostringstream* s) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      Flatten(*it, key, s);
    } else if (!it->is_array()) {
      *s << key << "," << Cell(*it) << "\n";
    }
  }
}

}  // namespace

std::string PartitionCsv(const json& summary) {
  return Table(summary.value("/planning/vehicles"_json_pointer, json::array()),
               {"area_m2", "share", "capacity_m2", "participated"}, "vehicle", "id");
}

std::string PathsCsv(const json& summary) {
  return Table(summary.value("/planning/vehicles"_json_pointer, json::array()),
               {"planner", "altitude_m", "cells", "turns", "revisits", "path_length_m",
                "flight_time_s", "waypoints"},
               "vehicle", "id");
}

std::string MosaicQualityCsv(const json& summary) {
  std::ostringstream s;
  s << "key,value\n";
  Flatten(summary.value("mosaic", json::object()), "", &s);
  return s.str();
}

std::string TimingCsv(const json& timing, const std::vector<std::string>& stages) {
  std::ostringstream s;
  s << "stage,time_s,peak_memory_mb\n";
  for (const std::string& st : stages) {
    const json t = timing.value(st, json());
    if (t.is_null()) continue;
    s << st << "," << Cell(t.value("time_s", json())) << "," << Cell(t.value("peak_memory_mb", json()))
      << "\n";
  }
  return s.str();
}

}  // namespace fleetmap::reports
