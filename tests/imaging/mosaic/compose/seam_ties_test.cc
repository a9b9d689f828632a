// Tie points along the seams: two nadir photos rendered over textured
// ground with a low hill on their seam. Placed over the plane, the two
// photos' views of the hill disagree by pixels; the seam tie points must
// find where the second photo really sees what the first sees there.
#include "imaging/mosaic/compose/seam_ties.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/test_util.h"

namespace fleetmap::imaging {
namespace {

constexpr double kPlaneZ = 100.0;
constexpr double kHeightM = 50.0;  // the cameras above the plane
constexpr double kBaseM = 20.0;    // between the two cameras, along x
constexpr int kWidth = 800, kHeight = 600;

// A hill of `hill_m` on the seam (x = 10 m), the plane elsewhere.
double Ground(double x, double y, double hill_m) {
  return kPlaneZ + hill_m * std::exp(-((x - 10) * (x - 10) + (y - 4) * (y - 4)) / (2 * 12.0 * 12.0));
}

// Soil-like texture: smoothed noise at 5 cm, the same for every photo.
class Texture {
 public:
  Texture() : noise_(2000, 2000, CV_32F) {
    cv::RNG rng(3);
    rng.fill(noise_, cv::RNG::UNIFORM, 0.0, 255.0);
    cv::GaussianBlur(noise_, noise_, cv::Size(0, 0), 4.0);
    cv::normalize(noise_, noise_, 20, 235, cv::NORM_MINMAX);
  }
  double At(double x, double y) const {
    const float gx = static_cast<float>((x + 40) / kCellM), gy = static_cast<float>((y + 50) / kCellM);
    cv::Mat out;
    cv::getRectSubPix(noise_, cv::Size(1, 1), cv::Point2f(gx, gy), out);
    return out.at<float>(0, 0);
  }

 private:
  static constexpr double kCellM = 0.05;
  cv::Mat noise_;
};

BundleResult TwoCameras() {
  BundleResult b;
  b.ground_z_m = kPlaneZ;
  Intrinsics in;
  in.f = 800;
  in.cx = kWidth / 2.0;
  in.cy = kHeight / 2.0;
  in.width = kWidth;
  in.height = kHeight;
  b.intrinsics.push_back(in);
  for (int i = 0; i < 2; ++i) {
    CameraEstimate c;
    c.angle_axis = Eigen::Vector3d(M_PI, 0, 0);  // looking down
    c.center = Eigen::Vector3d(i * kBaseM, 0, kPlaneZ + kHeightM);
    c.registered = true;
    b.cameras.push_back(c);
  }
  b.component = {0, 0};
  b.largest_group = 0;
  return b;
}

// Where pixel (u, v) of camera c meets the ground: along its ray, to the
// height of the ground under the point found.
Eigen::Vector3d GroundSeen(const BundleResult& b, int c, double u, double v, double hill_m = 1.0) {
  const Eigen::Vector3d o = b.cameras[c].center;
  const Eigen::Vector2d on_plane = BackProject(b, c, u, v);
  const Eigen::Vector3d dir = Eigen::Vector3d(on_plane.x(), on_plane.y(), kPlaneZ) - o;
  double z = kPlaneZ;
  Eigen::Vector3d p;
  for (int k = 0; k < 20; ++k) {
    p = o + dir * ((o.z() - z) / (o.z() - kPlaneZ));
    z = Ground(p.x(), p.y(), hill_m);
  }
  return p;
}

PhotoSet RenderedPhotos(const BundleResult& b, const std::filesystem::path& dir,
                        double hill_m = 1.0) {
  const Texture texture;
  PhotoSet set;
  for (int c = 0; c < 2; ++c) {
    cv::Mat image(kHeight, kWidth, CV_8UC3);
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const Eigen::Vector3d g = GroundSeen(b, c, u + 0.5, v + 0.5, hill_m);
        const auto level = cv::saturate_cast<uchar>(texture.At(g.x(), g.y()));
        image.at<cv::Vec3b>(v, u) = cv::Vec3b(level, level, level);
      }
    }
    Photo p;
    p.name = "photo" + std::to_string(c) + ".png";
    p.path = dir / p.name;
    p.width_px = kWidth;
    p.height_px = kHeight;
    p.gps = b.cameras[c].center;
    p.has_altitude = true;
    EXPECT_TRUE(cv::imwrite(p.path.string(), image));
    set.photos.push_back(p);
  }
  return set;
}

TEST(SeamTies, FindWhereTheSecondPhotoSeesAHillThePlaneMisplaces) {
  BundleResult b = TwoCameras();
  const PhotoSet set = RenderedPhotos(b, testing_util::FreshDir("seam_ties"));
  MosaicOptions o;
  o.seam_tie_step_m = 1.0;
  o.feature_width_px = kWidth;  // the photos at full size
  const SeamTies ties = AddSeamTiePoints(set, nullptr, o, &b);
  ASSERT_GT(ties.tried, 10);
  EXPECT_GT(ties.added, ties.tried * 3 / 4);
  ASSERT_EQ(static_cast<int>(b.tie_points.size()), ties.added);
  int on_hill = 0;
  double worst_px = 0, sq = 0;
  for (const TiePoint& tp : b.tie_points) {
    ASSERT_EQ(tp.seen.size(), 2u);
    EXPECT_NEAR(tp.xy.x(), kBaseM / 2, 1e-6);  // on the seam
    // What photo 1 really sees of the ground photo 0 sees there.
    const Eigen::Vector2d pa = tp.seen[0].second;
    const Eigen::Vector3d g = GroundSeen(b, 0, pa.x(), pa.y());
    double u, v, pu, pv;
    ASSERT_TRUE(ProjectPoint(b, 1, g, &u, &v));
    const double e = std::hypot(tp.seen[1].second.x() - u, tp.seen[1].second.y() - v);
    worst_px = std::max(worst_px, e);
    sq += e * e;
    // ... and where the plane would put it.
    const Eigen::Vector2d flat = BackProject(b, 0, pa.x(), pa.y());
    ASSERT_TRUE(ProjectPoint(b, 1, Eigen::Vector3d(flat.x(), flat.y(), kPlaneZ), &pu, &pv));
    if (std::hypot(pu - u, pv - v) > 2.0) ++on_hill;
  }
  // The hill moves most of them by 2 to 6.5 px; the ties find them within
  // the area match's own error on a slope.
  EXPECT_GT(on_hill, 15);
  EXPECT_LT(std::sqrt(sq / b.tie_points.size()), 0.5);
  EXPECT_LT(worst_px, 1.5);
}

// How far photo 1's view of the plane misses photo 0's at each tie point,
// as the block places them: photo 0's pixel onto the plane, into photo 1.
double SeamMisalignmentRmsPx(const BundleResult& b) {
  double sq = 0;
  for (const TiePoint& tp : b.tie_points) {
    const Eigen::Vector2d pa = tp.seen[0].second, pb = tp.seen[1].second;
    const Eigen::Vector2d g = BackProject(b, 0, pa.x(), pa.y());
    double u = 1e9, v = 1e9;
    EXPECT_TRUE(ProjectPoint(b, 1, Eigen::Vector3d(g.x(), g.y(), b.ground_z_m), &u, &v));
    sq += (u - pb.x()) * (u - pb.x()) + (v - pb.y()) * (v - pb.y());
  }
  return std::sqrt(sq / std::max<size_t>(1, b.tie_points.size()));
}

// Over flat ground, the second photo's pose wrong by 0.3 degrees of roll
// and 0.2 of yaw (what sparse features far from the seam leave): the seam
// tie points measure the misalignment, and the block adjusted over them
// closes the seam.
TEST(SeamTies, TheBlockAdjustedOverThemClosesTheSeam) {
  BundleResult truth = TwoCameras();
  for (CameraEstimate& c : truth.cameras) c.altitude_prior_m = c.center.z();
  const PhotoSet set = RenderedPhotos(truth, testing_util::FreshDir("seam_adjust"), 0.0);
  BundleResult b = truth;
  const Eigen::AngleAxisd wrong(
      Eigen::AngleAxisd(0.3 * M_PI / 180, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(0.2 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(b.cameras[1].angle_axis.norm(), b.cameras[1].angle_axis.normalized()));
  b.cameras[1].angle_axis = wrong.angle() * wrong.axis();
  MosaicOptions o;
  o.seam_tie_step_m = 1.0;
  o.feature_width_px = kWidth;
  const SeamTies ties = AddSeamTiePoints(set, nullptr, o, &b);
  ASSERT_GT(ties.added, 20);
  const double before_px = SeamMisalignmentRmsPx(b);
  EXPECT_GT(before_px, 3.0);
  const double rms_px = AdjustOverTiePoints(set, o, &b);
  EXPECT_LT(rms_px, 0.3);
  EXPECT_LT(SeamMisalignmentRmsPx(b), 0.3);
  // What AdjustBundle reported stays: no observations were counted here.
  EXPECT_EQ(b.observations, 0);
  EXPECT_EQ(b.cameras[1].observations, 0);
}

TEST(SeamTies, NoneWhenSwitchedOff) {
  BundleResult b = TwoCameras();
  MosaicOptions o;
  o.seam_tie_step_m = 0;
  const SeamTies ties = AddSeamTiePoints(PhotoSet(), nullptr, o, &b);
  EXPECT_EQ(ties.tried, 0);
  EXPECT_TRUE(b.tie_points.empty());
}

}  // namespace
}  // namespace fleetmap::imaging
