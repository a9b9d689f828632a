#pragma once
#include <memory>
#include <vector>

#include "mission/geo_frame.h"

class OGRCoordinateTransformation;

namespace fleetmap::mission {

/// EGM96 geoid heights through PROJ, from the grid that Debian's proj-data
/// ships (egm96_15.gtx): N = height of the geoid above the WGS84 ellipsoid,
/// so h (ellipsoid, as RFC 7946 positions carry) = H (above sea level) + N.
/// Throws fleetmap::Error (exit 3) when PROJ cannot find or apply the grid,
/// rather than falling back to N = 0. Not safe to use from several threads.
class Geoid {
 public:
  Geoid();
  /// Geoid undulation N at each position, m.
  std::vector<double> UndulationsM(const std::vector<LatLon>& at) const;
  double UndulationM(const LatLon& at) const { return UndulationsM({at}).front(); }

 private:
  std::shared_ptr<OGRCoordinateTransformation> to_ellipsoid_;
};

}  // namespace fleetmap::mission
