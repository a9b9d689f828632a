#include "reports/check_report.h"

#include <cmath>

#include "core/text_format.h"
#include "reports/photo_reasons.h"

namespace fleetmap::reports {
namespace {

using nlohmann::json;

std::string Esc(const std::string& s) { return XmlEscape(s); }

std::string Pct(const json& j) {
  return j.is_number() ? Fixed(j.get<double>() * 100, 1) : std::string("-");
}

void PlanSection(const json& p, std::ostringstream& h) {
  const int weak = p.value("weak_cells", 0), missed = p.value("missed_cells", 0);
  h << "<h2>Against the plan</h2>\n<p" << (weak + missed ? " class=\"bad\"" : "") << ">"
    << p.value("covered_cells", 0) << " of " << p.value("target_cells", 0)
    << " target cells covered, " << weak << " weak, " << missed
    << " missed (on the map: green covered, orange weak, red missed).</p>\n<table>"
    << "<tr><th></th><th>value</th></tr>\n"
    << "<tr><td>capture points</td><td>" << p.value("capture_points", 0) << "</td></tr>\n"
    << "<tr><td>capture points without a photo within " << Fixed(p.value("capture_radius_m", 0.0), 1)
    << " m</td><td>" << p["capture_points_without_photo"].size() << "</td></tr>\n"
    << "<tr><td>photos off the plan</td><td>" << p["photos_off_plan"].size() << "</td></tr>\n";
  const json& r = p.value("refly", json::object());
  for (const json& v : r.value("vehicles", json::array())) {
    h << "<tr><td>re-fly " << Esc(v.value("id", "")) << " (check/refly/)</td><td>"
      << v.value("cells", 0) << " cells, " << Fixed(v.value("flight_time_s", 0.0) / 60, 1)
      << " min, " << v.value("sorties", 1) << " sortie(s)</td></tr>\n";
  }
  if (r.contains("simulated")) {
    const json& s = r["simulated"];
    h << "<tr><td>re-fly flown in simulation</td><td>" << s.value("photographed_cells", json(0))
      << " of " << s.value("target_cells", json(0)) << " gap cells photographed, "
      << s.value("errors", json::array()).size() << " safety error(s)</td></tr>\n";
  }
  if (r.contains("problem")) {
    h << "<tr><td>re-fly</td><td style=\"text-align:left\" class=\"bad\">"
      << Esc(r.value("problem", "")) << "</td></tr>\n";
  }
  h << "</table>\n";
}

void StripSection(const json& strips, std::ostringstream& h) {
  if (strips.empty()) return;
  h << "<h2>Strips (" << strips.size() << ")</h2>\n<table><tr><th>strip</th><th>photos</th>"
    << "<th>heading (deg)</th><th>length (m)</th><th>front overlap, median (%)</th>"
    << "<th>front overlap, least (%)</th><th>side overlap, median (%)</th></tr>\n";
  int k = 0;
  for (const json& s : strips) {
    h << "<tr><td>" << ++k << "</td><td>" << s.value("photos", 0) << "</td><td>"
      << Fixed(s.value("heading_deg", 0.0), 0) << "</td><td>" << Fixed(s.value("length_m", 0.0), 0)
      << "</td><td>" << Pct(s["front_overlap_median"]) << "</td><td>" << Pct(s["front_overlap_min"])
      << "</td><td>" << Pct(s["side_overlap_median"]) << "</td></tr>\n";
  }
  h << "</table>\n";
}

void FlaggedSection(const json& flagged, const std::map<std::string, std::string>& thumbs,
                    std::ostringstream& h) {
  h << "<h2>Flagged photos (" << flagged.size() << ")</h2>\n";
  if (flagged.empty()) {
    h << "<p>None: every photo is sharp, well exposed, level and taken once.</p>\n";
    return;
  }
  h << "<table><tr><th>photo</th><th></th><th style=\"text-align:left\">why</th></tr>\n";
  for (const json& f : flagged) {
    const std::string name = f.value("photo", "");
    const auto t = thumbs.find(name);
    h << "<tr><td>" << Esc(name) << "</td><td>";
    if (t != thumbs.end()) {
      h << "<img alt=\"" << Esc(name) << "\" src=\"data:image/png;base64," << t->second << "\">";
    }
    h << "</td><td style=\"text-align:left\">";
    for (const json& why : f["flags"]) {
      h << "<b>" << Esc(why.value("kind", "")) << "</b>: " << Esc(why.value("why", "")) << "<br>";
    }
    h << "</td></tr>\n";
  }
  h << "</table>\n";
}

}  // namespace

void CheckSections(const json& check, const std::map<std::string, std::string>& thumbs,
                   std::ostringstream& h) {
  if (check.contains("plan")) PlanSection(check["plan"], h);
  FlaggedSection(check.value("flagged_photos", json::array()), thumbs, h);
  StripSection(check.value("strips", json::array()), h);
  const json& skipped = check.value("photos_skipped", json::array());
  if (!skipped.empty()) PhotoReasonsSection("Files that are not usable photos", skipped, h);
}

}  // namespace fleetmap::reports
