// Which homographies can map one nadir photo onto another, and RefitPair's
// refusal of the rest.
#include "imaging/mosaic/features/homography.h"

#include <gtest/gtest.h>

#include <cmath>

#include "imaging/mosaic/features/matching.h"

namespace fleetmap::imaging {
namespace {

constexpr double kW = 3600, kH = 2700;

cv::Matx33d Similarity(double scale, double angle_rad, double tx, double ty) {
  const double c = scale * std::cos(angle_rad), s = scale * std::sin(angle_rad);
  return {c, -s, tx, s, c, ty, 0, 0, 1};
}

TEST(Homography, ShiftsTurnsAndTheScalesOfAFleetsLayersArePlausible) {
  EXPECT_TRUE(PlausibleBetweenNadirPhotos(cv::Matx33d::eye(), kW, kH));
  EXPECT_TRUE(PlausibleBetweenNadirPhotos(Similarity(1.0, 2.5, 1500, -800), kW, kH));
  EXPECT_TRUE(PlausibleBetweenNadirPhotos(Similarity(2.5, 0.3, 0, 0), kW, kH));
  EXPECT_TRUE(PlausibleBetweenNadirPhotos(Similarity(0.4, -1.0, 0, 0), kW, kH));
  // A mild tilt: the far side a fifth smaller than the near one.
  EXPECT_TRUE(PlausibleBetweenNadirPhotos({1, 0, 0, 0, 1, 0, 0, 0.2 / kH, 1}, kW, kH));
}

TEST(Homography, FoldedSquashedMirroredOrBeyondTheHorizonIsNot) {
  // Every row of the photo onto one line: what repeated rows of a bare
  // field gave Seneca's IMG_0506 (its scale read 0.000 at the centre).
  EXPECT_FALSE(PlausibleBetweenNadirPhotos({1, 0, 0, 0, 0.001, 1000, 0, 0, 1}, kW, kH));
  EXPECT_FALSE(PlausibleBetweenNadirPhotos({-1, 0, kW, 0, 1, 0, 0, 0, 1}, kW, kH));  // mirror
  EXPECT_FALSE(PlausibleBetweenNadirPhotos(Similarity(5.0, 0, 0, 0), kW, kH));
  EXPECT_FALSE(PlausibleBetweenNadirPhotos(Similarity(0.2, 0, 0, 0), kW, kH));
  // The homography's horizon (w = 0) crosses the photo at y = 2000.
  EXPECT_FALSE(PlausibleBetweenNadirPhotos({1, 0, 0, 0, 1, 0, 0, -1.0 / 2000, 1}, kW, kH));
  EXPECT_LT(LocalScale({-1, 0, 0, 0, 1, 0, 0, 0, 1}, {10, 10}), 0.0);
}

// Matches that fit a homography exactly, but one that squashes a's photo
// onto a line of b: RefitPair must not keep the pair (before the check it
// returned true with every match an inlier).
TEST(Homography, RefitPairRefusesAPairWhoseHomographySquashesThePhoto) {
  std::vector<PhotoFeatures> f(2);
  PhotoPair pair;
  pair.a = 0;
  pair.b = 1;
  for (int j = 0; j < 8; ++j) {
    for (int i = 0; i < 10; ++i) {
      const float x = 150.0f + 330.0f * i, y = 120.0f + 330.0f * j;
      f[0].points.emplace_back(x, y);
      f[1].points.emplace_back(x, 1000.0f + 0.01f * y);
      pair.candidates.emplace_back(static_cast<int>(f[0].points.size()) - 1,
                                   static_cast<int>(f[1].points.size()) - 1);
    }
  }
  for (PhotoFeatures& p : f) p.size = cv::Size2d(kW, kH);
  MosaicOptions o;
  EXPECT_FALSE(RefitPair(f, o, nullptr, &pair));
  EXPECT_TRUE(pair.matches.empty());
  // The same matches shifted, not squashed, are kept.
  for (size_t k = 0; k < f[1].points.size(); ++k) f[1].points[k] = f[0].points[k] + cv::Point2f(40, -25);
  EXPECT_TRUE(RefitPair(f, o, nullptr, &pair));
  EXPECT_EQ(pair.matches.size(), f[0].points.size());
}

}  // namespace
}  // namespace fleetmap::imaging
