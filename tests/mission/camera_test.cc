#include "mission/camera.h"

#include <gtest/gtest.h>

#include "mission/platform.h"

namespace fleetmap::mission {
namespace {

TEST(Camera, FootprintFollowsSensorOverFocalLength) {
  Camera c;  // 6.17 x 4.55 mm sensor, 4.5 mm lens, 1280 x 960 px
  const Footprint f = c.FootprintAt(30.0);
  // tau_d / tau_h = I_d / l  =>  tau_d = 30 * 6.17 / 4.5
  EXPECT_NEAR(f.width_m, 30.0 * 6.17 / 4.5, 1e-9);
  EXPECT_NEAR(f.height_m, 30.0 * 4.55 / 4.5, 1e-9);
  EXPECT_NEAR(c.GsdAt(30.0), std::max(f.width_m / 1280, f.height_m / 960), 1e-12);
  EXPECT_NEAR(c.HfovDeg(), 68.9, 0.1);
}

TEST(Camera, RejectsNonPositiveFocalLength) {
  Camera c;
  c.focal_length_mm = 0;
  EXPECT_FALSE(c.Problem().empty());
}

TEST(Platform, BuiltinsCarryTableV) {
  auto p = BuiltinPlatforms();
  ASSERT_TRUE(p.count("hummingbird") && p.count("ar100"));
  EXPECT_DOUBLE_EQ(p["hummingbird"].autonomy_min, 25.0);
  EXPECT_DOUBLE_EQ(p["ar100"].autonomy_min, 20.0);
  EXPECT_DOUBLE_EQ(p["ar100"].diameter_m, 1.0);
  EXPECT_NEAR(p["hummingbird"].max_speed_mps, 13.89, 0.01);
  EXPECT_TRUE(p["hummingbird"].Problem().empty());
  EXPECT_TRUE(p["ar100"].Problem().empty());
}

}  // namespace
}  // namespace fleetmap::mission
