#include "mission/geo_frame.h"
#include "mission/geoid.h"

#include <gtest/gtest.h>

#include <random>

namespace fleetmap::mission {
namespace {

struct Known {
  double lat, lon;
  int zone;
  bool north;
  double easting, northing;  // from the Kruger series, independent of PROJ
};

TEST(GeoFrame, MatchesKnownUtmCoordinatesInBothHemispheres) {
  const Known known[] = {
      {40.1901889, -3.4822472, 30, true, 458949.874, 4448978.159},   // Belmonte
      {-33.0531, -68.8472, 19, false, 514265.390, 6342815.985},      // Mendoza
      {51.4778, -0.0015, 30, true, 708213.951, 5707224.543},         // Greenwich
      {-33.8568, 151.2153, 56, false, 334900.570, 6252288.753},      // Sydney
      {0.0, -3.0, 30, true, 500000.0, 0.0},                          // equator, CM
  };
  for (const Known& k : known) {
    GeoFrame f = GeoFrame::ForCentroid({k.lat, k.lon});
    EXPECT_EQ(f.zone(), k.zone) << k.lat << "," << k.lon;
    EXPECT_EQ(f.north(), k.north);
    EXPECT_EQ(f.epsg(), (k.north ? 32600 : 32700) + k.zone);
    const Utm u = f.ToUtm({k.lat, k.lon});
    EXPECT_NEAR(u.x(), k.easting, 0.01) << k.lat << "," << k.lon;
    EXPECT_NEAR(u.y(), k.northing, 0.01) << k.lat << "," << k.lon;
  }
}

TEST(GeoFrame, RoundTripIsBelowOneMillimetreAcrossTenKilometres) {
  for (const LatLon centre : {LatLon{40.19, -3.48}, LatLon{-33.05, -68.85},
                              LatLon{64.1, 21.9}, LatLon{-0.01, 179.99}}) {
    GeoFrame f = GeoFrame::ForCentroid(centre);
    const Utm c = f.ToUtm(centre);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> d(-5000.0, 5000.0);
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
      const Utm p = c + Utm(d(rng), d(rng));
      const Utm back = f.ToUtm(f.ToLatLon(p));
      worst = std::max(worst, (back - p).norm());
    }
    EXPECT_LT(worst, 1e-3) << centre.lat_deg << "," << centre.lon_deg;
  }
}

TEST(GeoFrame, ZoneFromLongitude) {
  EXPECT_EQ(UtmZoneOf(-180.0), 1);
  EXPECT_EQ(UtmZoneOf(-3.48), 30);
  EXPECT_EQ(UtmZoneOf(0.0), 31);
  EXPECT_EQ(UtmZoneOf(179.999), 60);
  EXPECT_EQ(UtmZoneOf(180.0), 1);
}

TEST(GeoFrame, RejectsPolarLatitudes) {
  EXPECT_THROW(GeoFrame::ForCentroid({85.0, 10.0}), std::exception);
  EXPECT_THROW(GeoFrame::ForZone(61, true), std::exception);
}

TEST(GeoFrame, WktNamesTheZone) {
  GeoFrame f = GeoFrame::ForZone(19, false);
  EXPECT_NE(f.Wkt().find("19S"), std::string::npos);
  EXPECT_EQ(f.ZoneName(), "19S");
}

// EGM96's geoid height at Belmonte, as `gdaltransform -s_srs EPSG:4326+5773
// -t_srs EPSG:4979` gives it (51.71 m), and at Santiago de Chile (26.87 m).
TEST(Geoid, UndulationIsEgm96sThroughProj) {
  const Geoid geoid;
  EXPECT_NEAR(geoid.UndulationM({40.19, -3.48}), 51.71, 0.01);
  const std::vector<double> n = geoid.UndulationsM({{40.19, -3.48}, {-33.45, -70.66}});
  ASSERT_EQ(n.size(), 2u);
  EXPECT_NEAR(n[0], 51.71, 0.01);
  EXPECT_NEAR(n[1], 26.87, 0.01);
}

}  // namespace
}  // namespace fleetmap::mission
