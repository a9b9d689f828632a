#include "reports/photo_reasons.h"

#include "core/text_format.h"

namespace fleetmap::reports {

void PhotoReasonsSection(const std::string& heading, const nlohmann::json& photos,
                         std::ostringstream& h) {
  h << "<h2>" << XmlEscape(heading) << " (" << photos.size() << ")</h2>\n"
    << "<table><tr><th>photo</th><th style=\"text-align:left\">why</th></tr>\n";
  for (const nlohmann::json& p : photos) {
    h << "<tr><td>" << XmlEscape(p.value("photo", "")) << "</td><td style=\"text-align:left\">"
      << XmlEscape(p.value("reason", "")) << "</td></tr>\n";
  }
  h << "</table>\n";
}

}  // namespace fleetmap::reports
