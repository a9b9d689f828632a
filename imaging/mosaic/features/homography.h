#pragma once
#include <opencv2/core.hpp>

namespace fleetmap::imaging {

/// `p` mapped by the homography `h`.
cv::Point2d Apply(const cv::Matx33d& h, cv::Point2d p);

/// How much `h` magnifies around `p`, signed: the square root of the
/// absolute determinant of its Jacobian there (the projective terms
/// included: a tilted camera's homography scales differently across the
/// image), negative where it mirrors.
double LocalScale(const cv::Matx33d& h, cv::Point2d p);

/// The largest magnification between two photos of one survey that a pair
/// may show: a fleet's altitude layers differ by up to 2.5 x (Belmonte's
/// 20 and 50 m), ORB's full pyramid spans 3.6 x.
constexpr double kMaxPairScale = 4.0;

/// Whether `h` can map one nadir photo of `width` x `height` px onto
/// another: at its centre and four corners it keeps the image in front
/// (no point on or beyond the homography's horizon), does not mirror, and
/// magnifies by between 1 / kMaxPairScale and kMaxPairScale. A repeated
/// pattern (rows of a bare field) can give RANSAC a homography that fits
/// its matches but folds or squashes the photo to a line.
bool PlausibleBetweenNadirPhotos(const cv::Matx33d& h, double width, double height);

}  // namespace fleetmap::imaging
