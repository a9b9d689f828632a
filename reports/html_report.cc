#include "reports/html_report.h"

#include "reports/check_report.h"
#include "reports/photo_reasons.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/json_text.h"
#include "core/text_format.h"
#include "reports/colour_ramp.h"

namespace fleetmap::reports {
namespace {

using nlohmann::json;

std::string Escape(const std::string& s) { return XmlEscape(s); }

// JSON safe inside a <script> element.
std::string ScriptJson(const json& j) {
  std::string s = JsonText(j);
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string Num(const json& j, int digits) {
  return j.is_number() ? Fixed(j.get<double>(), digits) : "-";
}
std::string Num(double v, int digits) { return std::isfinite(v) ? Fixed(v, digits) : "-"; }

// The seed's own figures (Barrientos et al. 2011, field 1, Belmonte).
constexpr double kPaperTableVII[3][4] = {  // h_ref, h, HE %, PE %
    {20, 20.67, 3.35, 2.3},
    {30, 28.95, 3.50, 1.5},
    {30, 28.69, 4.30, 2.5}};
constexpr double kPaperTableVIII[3][7] = {  // TE, T̄E, TC, TL, TM, P, battery %
    {141, 42, 183, 282.76, 465.76, 373.74, 7.64},
    {151, 45, 196.43, 81.85, 278.28, 339.75, 8.399},
    {213, 75, 288.02, 313.25, 601.27, 650.52, 12.39}};


// On a screen, a tablet or a phone in the field, and in print. Each table
// scrolls inside its own box (display:block), so the page never scrolls
// sideways; the map fills the width; the charts go to one column on a
// narrow screen. Print: landscape A4, the map one page high, no row or
// chart split across pages.
constexpr const char* kStyle =
    "<style>body{font-family:sans-serif;margin:1.5em;max-width:1200px;overflow-wrap:anywhere}"
    "table{border-collapse:collapse;margin:0.5em 0 1.5em;display:block;overflow-x:auto;"
    "width:max-content;max-width:100%}"
    "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right;overflow-wrap:normal}"
    "th{background:#eee}td:first-child,th:first-child{text-align:left}"
    // A figure and its unit stay on one line; text cells wrap.
    "td{white-space:nowrap}td[style*=left]{white-space:normal}"
    "#map{height:min(520px,70vh);margin-bottom:1em}.charts{display:grid;"
    "grid-template-columns:1fr 1fr;gap:1em}.charts>div{min-width:0;position:relative}"
    ".paper{color:#777}"
    ".legend{display:flex;flex-wrap:wrap;align-items:center;gap:0.6em;margin:0.5em 0 1.5em}"
    ".ramp{width:min(320px,60vw);height:16px;border:1px solid #888}"
    ".bad{color:#b00000;font-weight:bold}"
    "@media (max-width:700px){body{margin:0.6em}.charts{grid-template-columns:1fr}"
    "td,th{padding:2px 5px}}"
    "@page{size:A4 landscape;margin:12mm}"
    "@media print{body{margin:0;max-width:none;font-size:10pt}"
    "#map{height:150mm;break-inside:avoid}.leaflet-control-container{display:none}"
    "table{display:table;width:auto;max-width:none;font-size:8pt}tr{break-inside:avoid}"
    "h2{break-after:avoid}.charts>div{break-inside:avoid}}</style>\n";

// The page's map, charts and data: Leaflet layers, one Chart.js chart per
// canvas present.
constexpr const char* kScript = R"JS(<script>
(function () {
  const colours = ['#d62728', '#1f77b4', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2'];
  const map = L.map('map');
  const layers = {};
  let bounds = null;
  if (FLEETMAP.mosaic) {
    const b = L.latLngBounds(FLEETMAP.mosaic.bounds);
    layers['mosaic'] = L.imageOverlay(FLEETMAP.mosaic.png, b).addTo(map);
    bounds = b;
  }
  if (FLEETMAP.vegetation) {
    const b = L.latLngBounds(FLEETMAP.vegetation.bounds);
    layers['vegetation index'] = L.imageOverlay(FLEETMAP.vegetation.png, b);
    bounds = bounds || b;
  }
  const byVehicle = {};
  let n = 0;
  const colour = (v) => (v in byVehicle ? byVehicle[v] : (byVehicle[v] = colours[n++ % colours.length]));
  const style = (f) => ({color: colour(f.properties.vehicle), weight: 2, fillOpacity: 0.1});
  const partition = L.geoJSON(FLEETMAP.partition, {style: style}).addTo(map);
  layers['partition'] = partition;
  layers['paths'] = L.geoJSON(FLEETMAP.paths, {style: style}).addTo(map);
  layers['footprints'] = L.geoJSON(FLEETMAP.footprints, {
    style: (f) => ({color: colour(f.properties.vehicle), weight: 0.5, fillOpacity: 0})});
  const isZone = (f) => !f.properties.inclusion;
  layers['no-fly zones'] = L.geoJSON(FLEETMAP.fences, {filter: isZone,
    style: () => ({color: '#b00000', weight: 2, fillColor: '#ff0000', fillOpacity: 0.35})}).addTo(map);
  layers['geofences'] = L.geoJSON(FLEETMAP.fences, {filter: (f) => !isZone(f),
    style: (f) => ({color: colour(f.properties.vehicle), weight: 1.5, dashArray: '6 4', fillOpacity: 0})});
  const waypoints = L.layerGroup();
  (FLEETMAP.paths.features || []).forEach((f) => {
    (f.geometry.coordinates || []).forEach((c) => {
      L.circleMarker([c[1], c[0]], {radius: 2, color: colour(f.properties.vehicle)}).addTo(waypoints);
    });
  });
  layers['waypoints'] = waypoints;
  if ((FLEETMAP.cells.features || []).length) {
    const shade = {covered: '#2ca02c', weak: '#ff8c00', missed: '#e00000'};
    const cells = L.geoJSON(FLEETMAP.cells, {style: (f) => ({color: shade[f.properties.status],
      weight: 0.5, fillColor: shade[f.properties.status],
      fillOpacity: f.properties.status === 'covered' ? 0.15 : 0.55})}).addTo(map);
    layers['cells checked'] = cells;
    bounds = bounds || cells.getBounds();
  }
  if ((FLEETMAP.missed.features || []).length) {
    layers['cells never photographed'] = L.geoJSON(FLEETMAP.missed,
      {style: () => ({color: '#ff00ff', weight: 1, fillColor: '#ff00ff', fillOpacity: 0.5})}).addTo(map);
  }
  L.control.layers(null, layers).addTo(map);
  const extent = bounds || partition.getBounds();
  if (extent.isValid()) map.fitBounds(extent); else map.setView([0, 0], 2);
  // A dashed line in the vehicle's colour where its next sortie took off.
  const sortieMarks = {id: 'sortieMarks', afterDatasetsDraw(c) {
    const x = c.scales.x, area = c.chartArea, g = c.ctx;
    g.save();
    g.setLineDash([4, 3]);
    g.lineWidth = 1;
    FLEETMAP.series.forEach((s) => (s.sortie_starts || []).forEach((t) => {
      const px = x.getPixelForValue(t);
      g.strokeStyle = colour(s.vehicle);
      g.beginPath(); g.moveTo(px, area.top); g.lineTo(px, area.bottom); g.stroke();
    }));
    g.restore();
  }};
  const chart = (id, key, label) => {
    if (!document.getElementById('chart_' + id)) return;
    new Chart(document.getElementById('chart_' + id), {
      type: 'line',
      data: {datasets: FLEETMAP.series.map((s) => ({
        label: s.vehicle, borderColor: colour(s.vehicle), pointRadius: 0, borderWidth: 1,
        data: s.t.map((t, i) => ({x: t, y: s[key][i]}))}))},
      plugins: [sortieMarks],
      options: {animation: false, parsing: false,
        plugins: {title: {display: true, text: label}},
        scales: {x: {type: 'linear', title: {display: true, text: 'time (s)'}}}}});
  };
  chart('altitude', 'altitude', 'altitude (m)');
  chart('speed', 'speed', 'ground speed (m/s)');
  chart('battery', 'battery', 'battery (%)');
  chart('error', 'error', 'horizontal tracking error (m)');
  chart('wind', 'wind', 'wind at the vehicle (m/s)');
  console.log('fleetmap report ready');
})();
</script>
)JS";

void Head(const ReportInputs& in, std::ostringstream& h) {
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>" << Escape(in.title) << "</title>\n"
    << "<style>" << in.leaflet_css << "</style>\n"
    << kStyle << "</head><body>\n<h1>" << Escape(in.title) << "</h1>\n";
}

// One sentence on what the page is about: the mission, or the photos.
void Intro(const json& s, std::ostringstream& h) {
  if (s.contains("mission")) {
    const json& m = s["mission"];
    h << "<p>" << Num(m.value("field_area_m2", json()), 0) << " m² flyable, UTM zone "
      << Escape(m.value("utm_zone", "")) << " (EPSG:" << m.value("epsg", 0) << "), "
      << m.value("vehicles", 0) << (m.value("vehicles", 0) == 1 ? " vehicle" : " vehicles")
      << ", fleetmap "
      << Escape(m.value("fleetmap_version", "")) << ".</p>\n";
  } else if (s.contains("check")) {
    const json& c = s["check"];
    h << "<p>" << c.value("photos", 0) << " photos checked, " << c["flagged_photos"].size()
      << " flagged; heights from " << Escape(c.value("height_source", "")) << "; EPSG:"
      << c.value("epsg", 0) << ". The map under the cells is the quick preview (check/preview.tif).</p>\n";
  } else {
    const json& mo = s.value("mosaic", json::object());
    h << "<p>" << mo.value("photos_in_map", 0) << " of " << mo.value("photos_input", 0)
      << " photos in the map, EPSG:" << mo.value("epsg", 0) << ".</p>\n";
  }
  h << "<div id=\"map\"></div>\n";
}

// Each vehicle's share and plan against its lower bound, and the fleet's.
void VehiclePlanTable(const json& plan, std::ostringstream& h) {
  h << "<table><tr><th>vehicle</th><th>area (m²)</th><th>share (%)</th><th>cells</th>"
       "<th>turns</th><th>path (m)</th><th>flight (s)</th><th>lower bound (s)</th>"
       "<th>plan / bound</th><th>planner</th></tr>\n";
  for (const json& v : plan.value("vehicles", json::array())) {
    h << "<tr><td>" << Escape(v.value("id", "")) << "</td><td>" << Num(v.value("area_m2", json()), 0)
      << "</td><td>" << Num(v.value("share", json(0.0)).get<double>() * 100, 1) << "</td><td>"
      << v.value("cells", 0) << "</td><td>" << v.value("turns", 0) << "</td><td>"
      << Num(v.value("path_length_m", json()), 0) << "</td><td>"
      << Num(v.value("flight_time_s", json()), 0) << "</td><td>"
      << Num(v.value("lower_bound_s", json()), 0) << "</td><td>"
      << Num(v.value("plan_to_bound", json()), 2) << "</td><td>" << Escape(v.value("planner", ""))
      << "</td></tr>\n";
  }
  h << "<tr><td>fleet</td><td></td><td></td><td></td><td></td><td></td><td>"
    << Num(plan.value("done_time_s", json()), 0) << " (done)</td><td>"
    << Num(plan.value("lower_bound_s", json()), 0) << "</td><td>"
    << Num(plan.value("plan_to_bound", json()), 2) << "</td><td></td></tr>\n";
  h << "</table>\n<p>The lower bound: the climb and descent, the shortest way from the take-off "
       "site to a photo and back, every photo's stop, and one leg of the grid's smallest spacing "
       "between photos, and the way home and back for each sortie the packs force, by the "
       "planner's own flight-time model; the fleet's is its longest "
       "vehicle's, given the split, against the time the last one is done.</p>\n";
}

// Table II / VI: partition and planning, beside the paper's field 1 (only
// for that field) or the boustrophedon on the same grid.
void PartitionSection(const json& plan, const json& timing, bool paper, std::ostringstream& h) {
  const json& neg = plan.value("negotiation", json::object());
  h << "<h2>Partition and coverage (seed Tables II and VI)</h2>\n<table><tr><th></th>"
       "<th>negotiation rounds</th><th>messages</th><th>bytes</th><th>planning time (s)</th>"
       "<th>turns</th><th>QoS (%)</th></tr>\n"
    << "<tr><td>fleetmap</td><td>" << neg.value("rounds", 0) << "</td><td>"
    << neg.value("messages", 0) << "</td><td>" << neg.value("bytes", 0) << "</td><td>"
    << Num(timing.value("/plan/coverage_s"_json_pointer, json()), 4) << "</td><td>"
    << plan.value("total_turns", 0) << "</td><td>"
    << Num(plan.value("qos", json(0.0)).get<double>() * 100, 1) << "</td></tr>\n";
  if (paper) {
    h << "<tr class=\"paper\"><td>paper, field 1</td><td>36</td><td>-</td><td>-</td><td>0.19</td>"
         "<td>37 (9 / 8 / 20)</td><td>72</td></tr></table>\n";
  } else {
    h << "<tr class=\"paper\"><td>boustrophedon, same grid and shares</td><td>-</td><td>-</td>"
         "<td>-</td><td>-</td><td>"
      << plan.value("boustrophedon_turns", 0) << "</td><td>"
      << Num(plan.value("qos", json(0.0)).get<double>() * 100, 1) << "</td></tr></table>\n";
  }
  VehiclePlanTable(plan, h);
}

// The paper's row for its UAV k (0-2) under fleetmap's vehicle k.
void PaperFlightRow(int k, std::ostringstream& h) {
  const double* a = kPaperTableVII[k];
  const double* b = kPaperTableVIII[k];
  h << "<tr class=\"paper\"><td>paper UAV " << k + 1 << "</td><td>" << Fixed(a[1], 2)
    << "</td><td>" << Fixed(a[2], 2) << "</td><td>-</td><td>13 (base)</td><td>-</td><td>"
    << Fixed(a[3], 1) << "</td>";
  for (int c = 0; c < 7; ++c) h << "<td>" << Fixed(b[c], c == 6 ? 2 : 0) << "</td>";
  h << "</tr>\n";
}

// What happened beyond the plan: " (returned at the reserve)".
std::string FlightOutcomeNote(const json& v) {
  if (v.value("forced_landing", false)) return " <span class=\"bad\">(forced landing)</span>";
  if (v.value("aborted", false)) return " (aborted)";
  if (v.value("returned_home", false)) return " (returned at the reserve)";
  return "";
}

// The flights' errors (an empty battery in the air) and the approaches
// closer than the separation asked.
void SafetyList(const json& flight, std::ostringstream& h) {
  const json errors = flight.value("errors", json::array());
  const json breaches = flight.value("separation_breaches", json::array());
  if (errors.empty() && breaches.empty()) return;
  h << "<ul class=\"safety\">";
  for (const json& e : errors) h << "<li class=\"bad\">error: " << Escape(e.get<std::string>()) << "</li>";
  for (const json& b : breaches) h << "<li>" << Escape(b.get<std::string>()) << "</li>";
  h << "</ul>\n";
}

// Tables VII and VIII: flight metrics, with the paper's UAV 1-3 under
// fleetmap's first three vehicles when the mission is its field 1. PE is
// given against the truth and, as the seed could measure it, from the
// vehicle's own estimate; the paper's PE sits under the second.
void FlightSection(const json& flight, bool paper, std::ostringstream& h) {
  h << "<h2>Flights (seed Tables VII and VIII)</h2>\n<table><tr><th>vehicle</th>"
       "<th>h (m)</th><th>HE (%)</th><th>V (m/s)</th><th>VW (m/s)</th>"
       "<th>PE vs truth (%)</th><th>PE from its log (%)</th>"
       "<th>TE (s)</th><th>T̄E (s)</th><th>TC (s)</th><th>TL (s)</th><th>TM (s)</th>"
       "<th>P (m)</th><th>battery (%)</th><th>sorties</th><th>photos</th></tr>\n";
  int k = 0;
  for (const json& v : flight.value("vehicles", json::array())) {
    h << "<tr><td>" << Escape(v.value("id", "")) << "</td>";
    for (const char* key : {"mean_altitude_m", "altitude_error_pct", "mean_speed_mps"}) {
      h << "<td>" << Num(v.value(key, json()), 2) << "</td>";
    }
    h << "<td>" << Num(v.value("wind_mean_mps", json()), 1) << "</td><td>"
      << Num(v.value("position_error_pct", json()), 2) << "</td><td>"
      << Num(v.value("position_error_estimate_pct", json()), 2) << "</td>";
    for (const char* key : {"effective_time_s", "hover_time_s", "coverage_time_s", "grounded_time_s",
                            "mission_time_s", "path_length_m"}) {
      h << "<td>" << Num(v.value(key, json()), 0) << "</td>";
    }
    h << "<td>" << Num(v.value("battery_used_pct", json()), 1) << "</td><td>"
      << v.value("sorties", 1) << "</td><td>" << v.value("photos", 0) << " / "
      << v.value("photos_planned", 0) << FlightOutcomeNote(v) << "</td></tr>\n";
    if (paper && k < 3) PaperFlightRow(k, h);
    ++k;
  }
  const json closest = flight.value("min_separation_m", json());
  h << "</table>\n<p>";
  if (closest.is_number()) {
    h << "Closest approach of two vehicles: " << Num(closest, 1) << " m.";
  } else {
    h << "No two vehicles were in the air together.";
  }
  if (flight.contains("no_fly_clearance_m") && !flight["no_fly_clearance_m"].is_null()) {
    h << " Closest approach to a no-fly zone: " << Num(flight["no_fly_clearance_m"], 1) << " m.";
  }
  h << "</p>\n";
  if (flight.contains("qos_flown")) {
    h << "<p>QoS (seed eq. 14): " << Num(flight["qos_planned"].get<double>() * 100, 1)
      << " % planned, <b>" << Num(flight["qos_flown"].get<double>() * 100, 1)
      << " % flown</b> (" << flight.value("photographed_cells", 0) << " of "
      << flight.value("target_cells", 0)
      << " target cells photographed; the map shows the others in magenta).</p>\n";
  }
  SafetyList(flight, h);
}

// Table A.1 as an ablation: each row adds one thing to the one above it,
// so each difference shows one cause.
struct AblationRow {
  const char* controller;
  const char* shows;
};
constexpr AblationRow kAblation[] = {
    {"pid", "cascade PID, no trajectory feed-forward (the commercial baseline)"},
    {"pid_ff", "the same with the reference's acceleration fed forward: against pid, the "
               "feed-forward"},
    {"backstepping", "seed eqs. 7-12 with the same feed-forward: against pid_ff, the attitude law"},
    {"backstepping_fst", "with eq. 13's Frenet-Serret set-point rates (from the path's tangent, "
                         "normal, curvature and torsion): against backstepping, the FST"}};

// The attitude law's rate of the table's first rows, Hz (every physics step).
constexpr double kPhysicsRateHz = 400.0;

// A controller's PE (%) at a speed with its attitude law at a rate, or NaN.
double AblationPe(const json& table_a1, const std::string& controller, double speed_mps,
                  double attitude_rate_hz = kPhysicsRateHz) {
  for (const json& row : table_a1) {
    if (row.value("controller", "") == controller && row.value("speed_mps", 0.0) == speed_mps &&
        row.value("attitude_rate_hz", kPhysicsRateHz) == attitude_rate_hz) {
      return row.value("pe_pct", NAN);
    }
  }
  return NAN;
}

// The attitude rates the table holds, in its order.
std::vector<double> AblationRates(const json& table_a1) {
  std::vector<double> rates;
  for (const json& row : table_a1) {
    const double hz = row.value("attitude_rate_hz", kPhysicsRateHz);
    if (std::find(rates.begin(), rates.end(), hz) == rates.end()) rates.push_back(hz);
  }
  return rates;
}

// What the ablation says at 10 m/s, in one sentence, from its figures.
std::string AblationVerdict(const json& t) {
  const double pid = AblationPe(t, "pid", 10), ff = AblationPe(t, "pid_ff", 10),
               bs = AblationPe(t, "backstepping", 10), fst = AblationPe(t, "backstepping_fst", 10);
  if (!std::isfinite(pid + ff + bs + fst)) return "";
  std::string s = "At 10 m/s the feed-forward takes PID from " + Fixed(pid, 2) + " to " +
                  Fixed(ff, 2) + " %; the backstepping law with the same feed-forward gives " +
                  Fixed(bs, 2) + " %, and the FST set-points " + Fixed(fst, 2) + " %. ";
  s += fst < ff ? "Backstepping+FST beats PID with the same feed-forward."
                : "Backstepping+FST does not beat PID with the same feed-forward here: the "
                  "difference from plain PID is the feed-forward, not the attitude law.";
  return s;
}

// Table A.1: the four controllers of the ablation, with the paper's two
// rows for its field 1.
void ControllerSection(const json& table_a1, bool paper, std::ostringstream& h) {
  h << "<h2>Controllers (seed Table A.1): position error on a 25 m circle at 20 m in 10 m/s "
       "wind</h2>\n<table><tr><th>controller</th><th>attitude law</th><th>2 m/s</th>"
       "<th>5 m/s</th><th>10 m/s</th><th style=\"text-align:left\">what the row adds</th></tr>\n";
  for (double hz : AblationRates(table_a1)) {
    for (const AblationRow& r : kAblation) {
      h << "<tr><td>fleetmap " << r.controller << "</td><td>" << Num(hz, 0) << " Hz</td>";
      for (double v : {2.0, 5.0, 10.0}) {
        h << "<td>" << Num(AblationPe(table_a1, r.controller, v, hz), 2) << " %</td>";
      }
      h << "<td style=\"text-align:left\">"
        << (hz == kPhysicsRateHz ? r.shows : "the same, the attitude law at the seed's rate")
        << "</td></tr>\n";
    }
  }
  if (paper) {
    h << "<tr class=\"paper\"><td>paper PID</td><td>30 Hz</td><td>2.5 %</td><td>8 %</td>"
         "<td>23 %</td><td></td></tr>\n"
      << "<tr class=\"paper\"><td>paper backstepping+FST</td><td>30 Hz</td><td>1.2 %</td>"
         "<td>3.8 %</td><td>6.7 %</td><td></td></tr>";
  }
  h << "</table>\n<p>" << Escape(AblationVerdict(table_a1)) << "</p>\n";
}

// The map's quality.
// Of a mission's field; of the map's rectangle for `mosaic --images`.
void MapSection(const json& mosaic, bool mission, std::ostringstream& h) {
  auto row = [&](const char* label, const std::string& value) {
    h << "<tr><td>" << label << "</td><td>" << value << "</td></tr>\n";
  };
  h << "<h2>Map</h2>\n<table><tr><th></th><th>value</th></tr>\n";
  row("photos in the map", std::to_string(mosaic.value("photos_in_map", 0)) + " of " +
                               std::to_string(mosaic.value("photos_input", 0)) + " (" +
                               std::to_string(mosaic.value("photos_usable", 0)) + " readable)");
  row("connected components", std::to_string(mosaic.value("components", 0)));
  row("GSD (cm)", Num(mosaic.value("gsd_m", json(0.0)).get<double>() * 100, 2));
  row(mission ? "coverage of the field (%)" : "coverage of the map's rectangle (%)",
      Num(mosaic.value("coverage_pct", json()), 1));
  row("reprojection RMS (px)", Num(mosaic.value("reprojection_rms_px", json()), 2));
  if (mosaic.contains("tie_point_heights")) {
    const json& t = mosaic["tie_point_heights"];
    const bool free = t.value("model", "plane") == "free";
    row("tie points' heights",
        std::string(free ? "each its own" : "on the plane") + " (" +
            Num(t.value(free ? "free_sigma_px" : "plane_sigma_px", json()), 2) +
            " px per degree of freedom, against " +
            Num(t.value(free ? "plane_sigma_px" : "free_sigma_px", json()), 2) +
            (free ? " on the plane)" : " with each its own)"));
  }
  std::string seams = Num(mosaic.value("/seam_misalignment_px/rms"_json_pointer, json()), 2);
  if (mosaic.contains("seam_samples")) {
    seams += " (" + Num(mosaic.value("/seam_misalignment_px/count"_json_pointer, json()), 0) +
             " of " + Num(mosaic["seam_samples"], 0) +
             " samples measured; the others' two views do not correlate)";
  }
  row("seam misalignment RMS (px)", seams);
  if (mosaic.contains("seam_visibility")) {
    const json& v = mosaic["seam_visibility"];
    row("seam visibility (1: as the texture)",
        Num(v.value("ratio", json()), 2) + " (step " + Num(v.value("seam_step_dn", json()), 1) +
            " DN across seams, " + Num(v.value("control_step_dn", json()), 1) +
            " DN inside a photo; views differ on " +
            Num(v.value("disagreeing_share", json(0.0)).get<double>() * 100, 1) + " %)");
  }
  if (mosaic.contains("seam_finder") && mosaic["seam_finder"].value("model", "") == "graphcut") {
    const json& f = mosaic["seam_finder"];
    const double nodes = std::max(1.0, f.value("nodes", json(0)).get<double>());
    row("seams placed", "by graph cut: " +
                            Num(100.0 * f.value("moved_nodes", json(0)).get<double>() / nodes, 1) +
                            " % of the map moved off the nearest nadir");
  }
  if (mosaic.contains("ground")) {
    const json& g = mosaic["ground"];
    const bool dsm = g.contains("file") && g["file"].is_string();
    row("orthorectified onto",
        "the " + Escape(g.value("model", "plane")) +
            (dsm ? " (surface in map/dsm.tif, relief " + Num(g.value("relief_m", json()), 2) +
                       " m)"
                 : ""));
  }
  if (mosaic.contains("checkpoints")) {
    row("checkpoints RMS (m / GSD)", Num(mosaic["checkpoints"]["rms"], 3) + " / " +
                                         Num(mosaic["checkpoints"]["rms_gsd"], 1));
  }
  if (mosaic.contains("expected_gps_only_rms_m")) {
    row("placed by GPS alone, expected RMS (m)", Num(mosaic["expected_gps_only_rms_m"], 3));
  }
  h << "</table>\n";
}

// The vegetation index's legend: what its colours mean.
void VegetationSection(const json& v, std::ostringstream& h) {
  h << "<h2>Vegetation index: " << Escape(v.value("index", "")) << "</h2>\n<p>"
    << Escape(v.value("formula", "")) << ", at " << Num(v.value("gsd_m", json(0.0)), 2)
    << " m, in map/" << Escape(v.value("file", "")) << " (float, no data as NaN). "
    << "Switch it on in the map's layers.</p>\n<div class=\"legend\"><span>"
    << Num(v.value("p2", json()), 2) << "</span><span class=\"ramp\" style=\"background:"
    << RampCss() << "\"></span><span>" << Num(v.value("p98", json()), 2)
    << "</span><span>(2nd to 98th percentile; median " << Num(v.value("p50", json()), 2)
    << ")</span></div>\n";
}

void TimingSection(const json& t, const std::vector<std::string>& stages, std::ostringstream& h) {
  h << "<h2>Timing</h2>\n<table><tr><th>stage</th><th>time (s)</th><th>peak memory (MB)</th></tr>\n";
  for (const std::string& st : stages) {
    if (!t.contains(st)) continue;
    h << "<tr><td>" << st << "</td><td>" << Num(t[st].value("time_s", json()), 2) << "</td><td>"
      << Num(t[st].value("peak_memory_mb", json()), 0) << "</td></tr>\n";
  }
  h << "</table>\n";
}

void ChartsSection(const std::vector<VehicleSeries>& series, std::ostringstream& h) {
  h << "<h2>Flight logs</h2>\n";
  std::string swaps;
  for (const VehicleSeries& v : series) {
    if (v.sortie_starts_s.empty()) continue;
    swaps += (swaps.empty() ? "" : "; ") + Escape(v.vehicle) + " at";
    for (double t : v.sortie_starts_s) swaps += " " + Fixed(t, 0) + " s";
  }
  if (!swaps.empty()) {
    h << "<p>Dashed lines: a vehicle takes off on its next sortie, with a fresh pack (" << swaps
      << ").</p>\n";
  }
  h << "<div class=\"charts\">";
  for (const char* id : {"altitude", "speed", "battery", "error", "wind"}) {
    h << "<div><canvas id=\"chart_" << id << "\"></canvas></div>";
  }
  h << "</div>\n";
}

json OverlayJson(const Overlay& o) {
  if (o.png_base64.empty()) return json();
  return {{"png", "data:image/png;base64," + o.png_base64},
          {"bounds", {{o.bounds[0], o.bounds[1]}, {o.bounds[2], o.bounds[3]}}}};
}

// The libraries, the data as one object and the script that draws it.
void Scripts(const ReportInputs& in, std::ostringstream& h) {
  json series = json::array();
  for (const VehicleSeries& v : in.series) {
    series.push_back({{"vehicle", v.vehicle}, {"t", v.time_s}, {"altitude", v.altitude_m},
                      {"speed", v.speed_mps}, {"battery", v.battery_pct}, {"error", v.error_m},
                      {"wind", v.wind_mps}, {"sortie_starts", v.sortie_starts_s}});
  }
  const json none = {{"type", "FeatureCollection"}, {"features", json::array()}};
  auto or_empty = [&](const json& j) { return j.is_object() && !j.empty() ? j : none; };
  const json data = {{"partition", or_empty(in.partition)}, {"paths", or_empty(in.paths)},
                     {"footprints", or_empty(in.footprints)}, {"series", series},
                     {"fences", or_empty(in.fences)}, {"missed", or_empty(in.missed_cells)},
                     {"cells", or_empty(in.checked_cells)},
                     {"mosaic", OverlayJson(in.mosaic)},
                     {"vegetation", OverlayJson(in.vegetation)}};
  h << "<script>" << in.leaflet_js << "</script>\n<script>" << in.chart_js << "</script>\n"
    << "<script>const FLEETMAP = " << ScriptJson(data) << ";</script>\n"
    << kScript << "</body></html>\n";
}

}  // namespace

std::string HtmlReport(const ReportInputs& in) {
  const json& s = in.summary;
  const json& mosaic = s.value("mosaic", json::object());
  std::ostringstream h;
  Head(in, h);
  Intro(s, h);
  // The paper's figures only beside its own field (mission paper_reference).
  const bool paper = s.value("/mission/paper_reference"_json_pointer, json()) == "belmonte";
  if (s.contains("planning")) PartitionSection(s["planning"], in.timing, paper, h);
  if (s.contains("flight")) FlightSection(s["flight"], paper, h);
  if (!in.table_a1.empty()) ControllerSection(in.table_a1, paper, h);
  if (!mosaic.empty()) MapSection(mosaic, s.contains("mission"), h);
  if (mosaic.contains("vegetation_index") && !in.vegetation.png_base64.empty()) {
    VegetationSection(mosaic["vegetation_index"], h);
  }
  if (!mosaic.value("photos_not_in_map", json::array()).empty()) {
    PhotoReasonsSection("Photos not in the map", mosaic["photos_not_in_map"], h);
  }
  if (s.contains("check")) CheckSections(s["check"], in.thumbnails_png_base64, h);
  if (!in.timing.empty()) TimingSection(in.timing, in.stages, h);
  if (!in.series.empty()) ChartsSection(in.series, h);
  Scripts(in, h);
  return h.str();
}

}  // namespace fleetmap::reports
