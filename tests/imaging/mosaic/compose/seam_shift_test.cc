// The seam measure on a real photo (Seneca's IMG_0501, bare soil in
// furrows): unrelated patches of it must not pass for a measured shift,
// and a patch against itself shifted, blurred and noisy must.
#include "imaging/mosaic/compose/seam_shift.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/test_util.h"

namespace fleetmap::imaging {
namespace {

class SeamShift : public ::testing::Test {
 protected:
  void SetUp() override {
    photo_ = cv::imread(testing_util::SourcePath("tests/data/seneca/images/IMG_0501.jpg"),
                        cv::IMREAD_REDUCED_GRAYSCALE_2);
    ASSERT_FALSE(photo_.empty());
    cv::createHanningWindow(hann_, cv::Size(kSeamPatch, kSeamPatch), CV_64F);
  }
  cv::Mat Patch(int x, int y) const {
    cv::Mat p;
    photo_(cv::Rect(x, y, kSeamPatch, kSeamPatch)).convertTo(p, CV_64F);
    return p;
  }
  cv::Mat photo_, hann_;
};

TEST_F(SeamShift, UnrelatedGroundIsNotAMeasuredShift) {
  cv::RNG rng(11);
  int pairs = 0, measured = 0;
  while (pairs < 300) {
    const int x1 = rng.uniform(0, photo_.cols - kSeamPatch), y1 = rng.uniform(0, photo_.rows - kSeamPatch);
    const int x2 = rng.uniform(0, photo_.cols - kSeamPatch), y2 = rng.uniform(0, photo_.rows - kSeamPatch);
    if (std::abs(x1 - x2) < 4 * kSeamPatch && std::abs(y1 - y2) < 4 * kSeamPatch) continue;
    ++pairs;
    if (SeamShiftPx(Patch(x1, y1), Patch(x2, y2), hann_) >= 0) ++measured;
  }
  // The response alone (0.1) took 168 of them (56 %) for a shift.
  EXPECT_LE(measured, pairs / 100) << measured << " of " << pairs;
}

TEST_F(SeamShift, TheSameGroundShiftedIsMeasured) {
  cv::RNG rng(12);
  constexpr double kDx = 1.5, kDy = -2.25;
  double worst = 0;
  int measured = 0;
  for (int k = 0; k < 100; ++k) {
    const int x = rng.uniform(8, photo_.cols - kSeamPatch - 8), y = rng.uniform(8, photo_.rows - kSeamPatch - 8);
    // What b shows at p + shift is what a shows at p.
    const cv::Matx23d move(1, 0, x - kDx, 0, 1, y - kDy);
    cv::Mat b;
    cv::warpAffine(photo_, b, move, cv::Size(kSeamPatch, kSeamPatch),
                   cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    b.convertTo(b, CV_64F);
    cv::GaussianBlur(b, b, cv::Size(0, 0), 1.0);
    cv::Mat noise(b.size(), CV_64F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
    b += noise;
    const double shift = SeamShiftPx(Patch(x, y), b, hann_);
    if (shift < 0) continue;
    ++measured;
    worst = std::max(worst, std::fabs(shift - std::hypot(kDx, kDy)));
  }
  EXPECT_GE(measured, 95);
  EXPECT_LT(worst, 0.5);
}

}  // namespace
}  // namespace fleetmap::imaging
