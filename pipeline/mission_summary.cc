#include "pipeline/mission_summary.h"

#include <iomanip>

namespace fleetmap::pipeline {

void PrintMissionSummary(const Config& config, std::ostream& out) {
  const mission::Mission& m = config.mission;
  const mission::Field& f = m.field;
  const mission::Box box = f.Bounds();
  const mission::LatLon sw = m.frame.ToLatLon(box.min);
  const mission::LatLon ne = m.frame.ToLatLon(box.max);
  out << std::fixed;
  out << "mission  " << m.name << "  (" << m.source.string() << ")\n";
  out << "field    " << f.name << ": " << std::setprecision(2)
      << f.NetAreaM2() / 1e4 << " ha flyable, " << f.GrossAreaM2() / 1e4
      << " ha inside the boundary, " << f.no_fly.size() << " no-fly zone"
      << (f.no_fly.size() == 1 ? "" : "s") << ", perimeter "
      << std::setprecision(0) << f.PerimeterM() << " m\n";
  out << "crs      UTM zone " << m.frame.ZoneName() << ", EPSG:"
      << m.frame.epsg() << "\n";
  out << "bbox     " << std::setprecision(0) << box.WidthM() << " x "
      << box.HeightM() << " m; lat " << std::setprecision(6) << sw.lat_deg
      << " .. " << ne.lat_deg << ", lon " << sw.lon_deg << " .. "
      << ne.lon_deg << "\n";
  out << "sites    " << f.sites.size() << "\n";
  out << "fleet    " << m.fleet.size() << " vehicle"
      << (m.fleet.size() == 1 ? "" : "s") << "\n";
  out << "  " << std::left << std::setw(10) << "id" << std::setw(13)
      << "platform" << std::right << std::setw(11) << "altitude_m"
      << std::setw(10) << "speed_mps" << std::setw(14) << "autonomy_min"
      << std::setw(17) << "footprint_m" << std::setw(9) << "gsd_cm"
      << "  takeoff -> landing\n";
  for (const mission::Vehicle& v : m.fleet) {
    const mission::Footprint fp = v.FootprintM();
    std::ostringstream foot;
    foot << std::fixed << std::setprecision(1) << fp.width_m << " x "
         << fp.height_m;
    out << "  " << std::left << std::setw(10) << v.id << std::setw(13)
        << v.platform.name << std::right << std::setprecision(1)
        << std::setw(11) << v.altitude_m << std::setw(10) << v.speed_mps
        << std::setw(14) << v.platform.autonomy_min << std::setw(17)
        << foot.str() << std::setprecision(2) << std::setw(9)
        << v.camera.GsdAt(v.altitude_m) * 100.0 << "  " << v.takeoff.name
        << " -> " << v.landing.name << "\n";
  }
  out << "grid     " << planning::ToString(config.grid.mode)
      << (config.grid.mode == planning::GridMode::kFixed
              ? " " + std::to_string(config.grid.rows) + " x " +
                    std::to_string(config.grid.cols)
              : "")
      << ", separation " << planning::ToString(config.grid.separation)
      << "\n";
  out.unsetf(std::ios::fixed);
}

}  // namespace fleetmap::pipeline
