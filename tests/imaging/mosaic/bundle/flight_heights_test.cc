#include "imaging/mosaic/bundle/flight_heights.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

namespace fleetmap::imaging {
namespace {

// A consumer flight: 4 photos of the climb (10, 20, 30 and 45 m above the
// ground), then 80 survey photos at 60 m, while the GPS altitude drifts up
// by 100 m from the first photo to the last; the image scale of each
// survey photo's pairs is known to 10 %.
struct Flight {
  std::vector<HeightClues> clues;
  std::vector<int> order;
};

Flight ConsumerFlight(double drift_m) {
  Flight f;
  std::mt19937 rng(2011);
  std::normal_distribution<double> gps(0.0, 2.0), scale(1.0, 0.1);
  const double climb[] = {10, 20, 30, 45};
  const int n = 84;
  for (int i = 0; i < n; ++i) {
    HeightClues c;
    const double h = i < 4 ? climb[i] : 60.0;
    c.has_altitude = true;
    c.altitude_m = 300.0 + h + drift_m * i / (n - 1) + gps(rng);
    if (i >= 4) c.scale_heights_m = {h * scale(rng), h * scale(rng)};
    f.clues.push_back(c);
  }
  f.order.resize(n);
  std::iota(f.order.begin(), f.order.end(), 0);
  return f;
}

TEST(EstimateHeights, ClimbPhotosAreLeftOutAndTheDriftIsMeasured) {
  const Flight f = ConsumerFlight(100.0);
  const FlightHeights h = EstimateHeights(f.clues, f.order);
  ASSERT_TRUE(h.known);
  EXPECT_NEAR(h.survey_height_m, 60.0, 3.0);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(h.left_out[i].empty()) << "climb photo " << i;
  EXPECT_NE(h.left_out[0].find("climb"), std::string::npos) << h.left_out[0];
  // 45 m is within the factor of 60 m: a photo still close enough to map.
  EXPECT_TRUE(h.left_out[3].empty()) << h.left_out[3];
  for (size_t i = 4; i < f.clues.size(); ++i) {
    EXPECT_TRUE(h.left_out[i].empty()) << i << ": " << h.left_out[i];
    EXPECT_NEAR(h.height_m[i], 60.0, 10.0) << i;
  }
  EXPECT_NEAR(h.altitude_drift_m, 100.0, 15.0);
  EXPECT_NEAR(h.ground_z_m, 300.0 + 50.0, 10.0);  // at the flight's median level
}

TEST(EstimateHeights, SteadyAltitudesShowNoDriftAndLoseNoPhoto) {
  Flight f = ConsumerFlight(0.0);
  f.clues.erase(f.clues.begin(), f.clues.begin() + 4);
  f.order.resize(f.clues.size());
  const FlightHeights h = EstimateHeights(f.clues, f.order);
  EXPECT_LT(h.altitude_drift_m, 6.0);
  for (const std::string& why : h.left_out) EXPECT_TRUE(why.empty()) << why;
}

// A fleet of three at 40, 50 and 60 m, flying at once: in capture order the
// altitudes jump between the layers photo by photo. Their running median
// once read as 19 m of drift on Belmonte's photos (mosaic --images).
TEST(EstimateHeights, AFleetsAltitudeLayersInterleavedInTimeAreNoDrift) {
  Flight f;
  std::mt19937 rng(2011);
  std::normal_distribution<double> gps(0.0, 2.0), scale(1.0, 0.1);
  std::uniform_int_distribution<int> layer(0, 2);
  for (int i = 0; i < 120; ++i) {
    // Runs of photos from one vehicle, as their clocks interleave them.
    const double h = 40.0 + 10.0 * ((i / 3 + layer(rng)) % 3);
    HeightClues c;
    c.has_altitude = true;
    c.altitude_m = 600.0 + h + gps(rng);
    c.scale_heights_m = {h * scale(rng), h * scale(rng), h * scale(rng)};
    f.clues.push_back(c);
    f.order.push_back(i);
  }
  const FlightHeights h = EstimateHeights(f.clues, f.order);
  EXPECT_LT(h.altitude_drift_m, 6.0);
  EXPECT_NEAR(h.ground_z_m, 600.0, 3.0);
  for (size_t i = 0; i < f.clues.size(); ++i) {
    EXPECT_TRUE(h.left_out[i].empty()) << i << ": " << h.left_out[i];
    EXPECT_NEAR(h.height_m[i], f.clues[i].altitude_m - 600.0, 4.0) << i;
  }
}

// Belmonte's fleet in layers 12.2 m apart (20, 32.2 and 44.4 m: the
// highest 2.2 times the lowest), interleaved in time, after three photos of
// a climb at 8 m. Judged against one survey height (32 m), 20 m photos
// among 44 m neighbours were taken for climb photos: mosaic --images left
// av1_013, av1_034 and av1_036 out of Belmonte's map.
TEST(EstimateHeights, EachLayerOfAFleetIsASurveyHeightAndTheClimbStillIsNot) {
  Flight f;
  std::mt19937 rng(2011);
  std::normal_distribution<double> gps(0.0, 2.0), scale(1.0, 0.1);
  std::uniform_int_distribution<int> layer(0, 2);
  for (int i = 0; i < 153; ++i) {
    const double h = i < 3 ? 8.0 : 20.0 + 12.2 * ((i / 2 + layer(rng)) % 3);
    HeightClues c;
    c.has_altitude = true;
    c.altitude_m = 600.0 + h + gps(rng);
    c.scale_heights_m = {h * scale(rng), h * scale(rng)};
    f.clues.push_back(c);
    f.order.push_back(i);
  }
  const FlightHeights h = EstimateHeights(f.clues, f.order);
  for (int i = 0; i < 3; ++i) EXPECT_NE(h.left_out[i].find("climb"), std::string::npos) << i;
  int kept = 0;
  for (size_t i = 3; i < f.clues.size(); ++i) {
    EXPECT_TRUE(h.left_out[i].empty()) << i << " at " << f.clues[i].altitude_m - 600.0
                                       << " m: " << h.left_out[i];
    kept += h.left_out[i].empty() ? 1 : 0;
  }
  EXPECT_EQ(kept, 150);
}

TEST(EstimateHeights, TheRelativeAltitudeTellsTheDescentApart) {
  Flight f = ConsumerFlight(0.0);
  for (size_t i = 0; i < f.clues.size(); ++i) {
    f.clues[i].has_relative_altitude = true;
    f.clues[i].relative_altitude_m = i + 2 == f.clues.size() ? 12.0 : 60.0;
  }
  const FlightHeights h = EstimateHeights(f.clues, f.order);
  EXPECT_NE(h.left_out[f.clues.size() - 2].find("relative altitude"), std::string::npos);
}

TEST(EstimateHeights, NoImageScaleIsNoEstimate) {
  Flight f = ConsumerFlight(0.0);
  for (HeightClues& c : f.clues) c.scale_heights_m.clear();
  EXPECT_FALSE(EstimateHeights(f.clues, f.order).known);
}

}  // namespace
}  // namespace fleetmap::imaging
