// The seams' visibility against the field's own texture (issue 35, part 5).
#include "imaging/mosaic/compose/seam_visibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace fleetmap::imaging {
namespace {

constexpr int kSide = 512;

// A 512 x 512 px block of one textured ground, its left half from photo 0
// and its right half from photo 1, that one `brighter` DN brighter.
// `feather_px` wide: the brightness ramps across the seam, as the blend does.
void TwoPhotoBlock(float brighter, cv::Mat* bgra, cv::Mat* labels, int feather_px = 0) {
  cv::Mat noise(kSide, kSide, CV_32F);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 120.0, 25.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 3.0);
  bgra->create(kSide, kSide, CV_8UC4);
  labels->create(kSide, kSide, CV_32S);
  for (int y = 0; y < kSide; ++y) {
    for (int x = 0; x < kSide; ++x) {
      const bool right = x >= kSide / 2;
      const float from_seam = x - kSide / 2 + 0.5f;
      const float share =
          feather_px > 0 ? std::clamp(0.5f + from_seam / feather_px, 0.0f, 1.0f) : (right ? 1.0f : 0.0f);
      const auto v = cv::saturate_cast<uchar>(noise.at<float>(y, x) + share * brighter);
      bgra->at<cv::Vec4b>(y, x) = cv::Vec4b(v, v, v, 255);
      labels->at<int>(y, x) = right ? 1 : 0;
    }
  }
}

TEST(SeamVisibility, ASeamBetweenPhotosThatAgreeShowsNoMoreThanTheTexture) {
  cv::Mat bgra, labels;
  TwoPhotoBlock(0.0f, &bgra, &labels);
  SeamVisibility v;
  MeasureSeamVisibility(bgra, labels, &v);
  EXPECT_EQ(v.seam_steps, kSide / kVisibilityScale);  // one crossing a row of cells
  EXPECT_GT(v.control_steps, 20);
  EXPECT_GT(v.Ratio(), 0.5);
  EXPECT_LT(v.Ratio(), 1.6);
}

TEST(SeamVisibility, APhotoBrighterBy12DnMakesItsSeamStandOut) {
  cv::Mat bgra, labels;
  TwoPhotoBlock(12.0f, &bgra, &labels);
  SeamVisibility v;
  MeasureSeamVisibility(bgra, labels, &v);
  EXPECT_NEAR(v.SeamStepDn(), 12.0, 2.0);
  EXPECT_GT(v.Ratio(), 4.0) << "seam " << v.SeamStepDn() << " DN, control " << v.ControlStepDn();
}

// The map's 1 m feather is about 28 px at Seneca's 3.5 cm: the step is seen
// whole only from beyond the ramp (at an 8 px reach, 5.0 DN of the 12).
TEST(SeamVisibility, AStepFeatheredOver28PxIsSeenWhole) {
  cv::Mat bgra, labels;
  TwoPhotoBlock(12.0f, &bgra, &labels, 28);
  SeamVisibility v;
  MeasureSeamVisibility(bgra, labels, &v);
  EXPECT_GT(v.SeamStepDn(), 9.0);
  EXPECT_GT(v.Ratio(), 4.0) << "seam " << v.SeamStepDn() << " DN, control " << v.ControlStepDn();
}

TEST(SeamVisibility, CellsWithoutDataAndBlocksOfOnePhotoGiveNoCrossing) {
  cv::Mat bgra, labels;
  TwoPhotoBlock(12.0f, &bgra, &labels);
  bgra.colRange(kSide / 2 - 8, kSide / 2 + 8).setTo(cv::Scalar(0, 0, 0, 0));  // the seam's ground has no data
  labels.colRange(kSide / 2 - 8, kSide / 2 + 8).setTo(cv::Scalar(-1));
  SeamVisibility v;
  MeasureSeamVisibility(bgra, labels, &v);
  EXPECT_EQ(v.seam_steps, 0);
  labels.setTo(cv::Scalar(0));
  TwoPhotoBlock(12.0f, &bgra, &labels);
  labels.setTo(cv::Scalar(0));
  SeamVisibility one;
  MeasureSeamVisibility(bgra, labels, &one);
  EXPECT_EQ(one.seam_steps, 0);
  EXPECT_EQ(one.Ratio(), 0.0);
}

}  // namespace
}  // namespace fleetmap::imaging
