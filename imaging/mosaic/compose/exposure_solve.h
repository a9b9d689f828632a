#pragma once
// What the gain compensators share (exposure.cc): the overlaps' samples,
// the levels and the sparse solve.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <vector>

#include "imaging/mosaic/compose/exposure.h"

namespace fleetmap::imaging {

/// Where two photos see the same ground: their colours (after the
/// vignetting) averaged over each of 3 x 3 parts of the first photo, with
/// where in each photo that part lies, as (u - cx) / width, (v - cy) / height.
constexpr int kOverlapParts = 3;
struct OverlapPart {
  cv::Vec3d a, b;  ///< mean colours
  double ax = 0, ay = 0, bx = 0, by = 0;
  int count = 0;
};
struct Overlap {
  int a = 0, b = 0;
  std::array<OverlapPart, kOverlapParts * kOverlapParts> parts;
};

/// Photo c's colour where it sees ground point g, from its preview (enough
/// for brightness over a photo), the vignetting removed, and the pixel.
bool SampleColour(const GainInputs& in, int c, const Eigen::Vector2d& g, cv::Vec3f* colour,
                  double* u, double* v);

/// The overlaps of `pairs` (those with at least 10 samples).
std::vector<Overlap> Overlaps(const GainInputs& in, const std::vector<PhotoPair>& pairs);

/// Every two registered photos whose footprints, as boxes, overlap by at
/// least a fifth of the smaller one.
std::vector<PhotoPair> OverlappingPairs(const BundleResult& b);

/// The solution of (A + prior I) x = rhs, A given as triplets (summed where
/// they repeat); `fallback` (what the prior pulls towards) if it cannot be
/// solved.
Eigen::VectorXd SolveNormalEquations(int n, std::vector<Eigen::Triplet<double>>* a, double prior,
                                     const Eigen::VectorXd& rhs, double fallback);

/// An overlap's mean colours in channel `ch` over all its parts, and its
/// samples.
void OverlapMeans(const Overlap& o, int ch, double* ma, double* mb, int* count);

/// Per photo and channel, the level that makes the overlaps agree.
std::vector<cv::Vec3d> Levels(const std::vector<Overlap>& overlaps, int n);

/// The luminance of a colour at a level.
double Luminance(const cv::Vec3d& bgr, const cv::Vec3d& level);

/// The field model (gain_field.cc).
std::unique_ptr<GainCompensator> MakeFieldCompensator();

}  // namespace fleetmap::imaging
