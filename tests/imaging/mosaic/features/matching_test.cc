// The two-stage matcher and the photo cache's schedule, on synthetic
// photos with a known overlap.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "imaging/mosaic/features/matching.h"
#include "imaging/mosaic/mosaic.h"
#include "imaging/mosaic/compose/ortho.h"

namespace fleetmap::imaging {
namespace {

namespace fs = std::filesystem;

// Fixed-seed texture: blurred noise plus random disks, like a crop field
// seen from above (features everywhere, none of them unique by itself).
cv::Mat Texture(int seed, int width, int height) {
  cv::RNG rng(seed);
  cv::Mat noise(height, width, CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  for (int k = 0; k < 3000; ++k) {
    cv::circle(noise, cv::Point(rng.uniform(0, width), rng.uniform(0, height)),
               rng.uniform(2, 9), cv::Scalar::all(rng.uniform(0, 255)), cv::FILLED);
  }
  return noise;
}

class TwoStageMatching : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("fleetmap_matching_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const cv::Mat field = Texture(7, 1400, 900);
    // a and b overlap by 1000 x 700 px, b shifted by (+300, +150);
    // c is another field.
    Add("a.png", field(cv::Rect(0, 0, 1100, 750)));
    Add("b.png", field(cv::Rect(300, 150, 1100, 750)));
    Add("c.png", Texture(8, 1100, 750));
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Add(const std::string& name, const cv::Mat& image) {
    ASSERT_TRUE(cv::imwrite((dir_ / name).string(), image));
    Photo p;
    p.path = dir_ / name;
    p.name = name;
    p.width_px = image.cols;
    p.height_px = image.rows;
    set_.photos.push_back(p);
  }
  fs::path dir_;
  PhotoSet set_;
};

TEST_F(TwoStageMatching, AnchorsAreTheStrongestFeaturesSpreadOverThePhoto) {
  MosaicOptions o;
  o.anchor_features = 300;
  const std::vector<PhotoFeatures> f = DetectFeatures(set_, o);
  ASSERT_EQ(f.size(), 3u);
  ASSERT_GT(f[0].points.size(), 1000u);
  ASSERT_EQ(f[0].anchors.size(), 300u);
  ASSERT_EQ(f[0].anchor_descriptors.rows, 300);
  int quadrant[4] = {};
  for (size_t k = 0; k < f[0].anchors.size(); ++k) {
    const int i = f[0].anchors[k];
    if (k > 0) {
      EXPECT_LT(f[0].anchors[k - 1], i);  // sorted, no repeats
    }
    const cv::Point2f p = f[0].points[i];
    ++quadrant[(p.x > 550 ? 1 : 0) + (p.y > 375 ? 2 : 0)];
    EXPECT_EQ(cv::norm(f[0].descriptors.row(i), f[0].anchor_descriptors.row(static_cast<int>(k)),
                       cv::NORM_HAMMING),
              0.0);
  }
  for (int q : quadrant) EXPECT_GT(q, 50);  // a quarter would be 75
}

// The strongest responses cluster where the contrast is high (here the
// left third); the features matched in every pair reach the rest too.
TEST_F(TwoStageMatching, TheGuidedFeaturesAreSpreadOverTheWholePhoto) {
  cv::Mat photo = Texture(9, 1200, 900);
  cv::Mat dull = photo(cv::Rect(400, 0, 800, 900));
  dull.convertTo(dull, -1, 0.5, 40);
  set_.photos.clear();
  Add("contrast.png", photo);
  MosaicOptions o;
  const std::vector<PhotoFeatures> f = DetectFeatures(set_, o);
  ASSERT_EQ(f.size(), 1u);
  ASSERT_EQ(f[0].strong, o.guided_features);
  int in_dull = 0;
  for (int k = 0; k < f[0].strong; ++k) in_dull += f[0].points[k].x > 400;
  // Spread, 388 of the 2 000 are in the dull two thirds; the strongest
  // 2 000 put 24 there. (ORB keeps its 6 000 strongest: most are still in
  // the bright third.)
  EXPECT_GT(in_dull, 300);
}

TEST_F(TwoStageMatching, FindsTheOverlapBeyondTheAnchorsAndDropsThePairThatDoesNotOverlap) {
  MosaicOptions o;
  o.anchor_features = 300;
  const std::vector<PhotoFeatures> f = DetectFeatures(set_, o);
  const std::vector<PhotoPair> pairs = MatchPairs(f, {{0, 1}, {0, 2}, {1, 2}}, o);
  ASSERT_EQ(pairs.size(), 1u);
  const PhotoPair& p = pairs[0];
  EXPECT_EQ(p.a, 0);
  EXPECT_EQ(p.b, 1);
  // The guided stage matches far more features than there are anchors.
  EXPECT_GT(p.matches.size(), 450u);
  // A shift of (-300, -150) from a to b.
  const cv::Vec3d q = p.a_to_b * cv::Vec3d(700, 500, 1);
  EXPECT_NEAR(q[0] / q[2], 400.0, 0.5);
  EXPECT_NEAR(q[1] / q[2], 350.0, 0.5);
  for (auto [i, j] : p.matches) {
    EXPECT_NEAR(f[0].points[i].x - 300, f[1].points[j].x, 3.0);
    EXPECT_NEAR(f[0].points[i].y - 150, f[1].points[j].y, 3.0);
  }
}

TEST_F(TwoStageMatching, PhotosFromHeightsFarApartNeedTheFullPyramid) {
  // b is a's middle seen from twice nearer (a fleet at 50 and 100 m):
  // beyond what three levels 1.2 apart span (1.44), within eight's (3.6).
  const cv::Mat a = cv::imread(set_.photos[0].path.string());
  cv::Mat near;
  cv::resize(a(cv::Rect(275, 188, 550, 375)), near, cv::Size(1100, 750), 0, 0, cv::INTER_LINEAR);
  Add("near.png", near);
  auto matches = [&](int levels) {
    MosaicOptions o;
    o.pyramid_levels = levels;
    const std::vector<PhotoFeatures> f = DetectFeatures(set_, o);
    const std::vector<PhotoPair> pairs = MatchPairs(f, {{0, 3}}, o);
    return pairs.empty() ? 0 : static_cast<int>(pairs[0].matches.size());
  };
  const int short_pyramid = matches(3), full_pyramid = matches(8);
  EXPECT_LT(short_pyramid, 25);
  EXPECT_GT(full_pyramid, 100);
}

// Whether a block that came apart is worth detecting again on 8 levels:
// only when its groups' photos differ in scale by more than 3 span. Seneca's
// fixed wing (one height, 12 groups over bare soil) once paid for the second
// pass on every run, 26 s of its 104, because one lone photo's guessed
// height was 1.37 x its neighbours'.
TEST(PyramidRetry, OnlyGroupsFarApartInScaleAskForMoreLevels) {
  BundleResult b;
  b.ground_z_m = 100.0;
  b.cameras.resize(5);
  b.component = {0, 0, 2, 2, 4};
  const double heights[] = {50, 52, 60, 62, 30};  // photo 4: alone, its geotag's guess
  for (int i = 0; i < 5; ++i) {
    b.cameras[i].center.z() = 100.0 + heights[i];
    b.cameras[i].registered = i < 4;
  }
  // One height: the groups differ by 1.2 x, within 3 levels' span.
  EXPECT_NEAR(WidestScaleRatio(b, {{0, 1}, {0, 2}, {3, 4}, {0, 4}}), 1.2, 1e-9);
  EXPECT_LE(WidestScaleRatio(b, {{0, 1}, {0, 2}, {3, 4}, {0, 4}}), kShortPyramidSpan);
  // A fleet at 50 and 100 m: the second group twice as high.
  b.cameras[2].center.z() = b.cameras[3].center.z() = 200.0;
  EXPECT_NEAR(WidestScaleRatio(b, {{0, 2}}), 2.0, 1e-9);
  EXPECT_GT(WidestScaleRatio(b, {{0, 2}}), kShortPyramidSpan);
  // Pairs inside a group say nothing.
  EXPECT_EQ(WidestScaleRatio(b, {{0, 1}, {2, 3}}), 1.0);
}

TEST_F(TwoStageMatching, TheCacheDecodesEachPhotoOnceWhenItKnowsTheSchedule) {
  // Three photos of 1.6 MB, a budget of two. Photo 0 is needed in steps
  // 0-2, photo 1 in step 0, photo 2 in step 1, photo 0 again in step 2.
  // Least recently used decodes photo 0 twice; the schedule does not.
  auto run = [&](bool schedule) {
    PhotoCache cache(set_, 2.0 * 1100 * 750 * 3 / 1048576.0 + 0.01);
    if (schedule) cache.Schedule({{0, 1, 2}, {0}, {1}});
    const std::vector<std::vector<int>> steps{{0, 1}, {2, 0}, {0}};
    for (size_t s = 0; s < steps.size(); ++s) {
      if (schedule) cache.Advance(static_cast<int>(s));
      for (int photo : steps[s]) EXPECT_FALSE(cache.Get(photo)->empty());
    }
    EXPECT_LE(cache.peak_bytes(), 2ll * 1100 * 750 * 3);
    return cache.decodes();
  };
  EXPECT_EQ(run(false), 4);
  EXPECT_EQ(run(true), 3);
}

}  // namespace
}  // namespace fleetmap::imaging
