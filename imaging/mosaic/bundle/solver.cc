#include "imaging/mosaic/bundle/solver.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/process_memory.h"
#include "imaging/mosaic/bundle/cost_functions.h"

namespace fleetmap::imaging::bundle {
namespace {

// The Huber loss's scale on every observation, px.
constexpr double kHuberPx = 2.0;
// After the first pass, observations farther than this from their
// reprojection are left out of the second, px.
constexpr double kOutlierPx = 4.0;

// The adjustment with the heights free is kept when its reprojection error
// per degree of freedom is at most this fraction of the plane's: over a
// flat field the two differ only by the points' noise, and the plane is
// the better model.
constexpr double kFreeHeightsBetter = 0.9;

// The unknowns other than the ground points, in one block of memory in a
// fixed order: each camera's rotation and centre, each camera model's
// intrinsics, the ground's height. Ceres orders the parameter blocks of an
// elimination group by their addresses, so blocks in separate vectors came
// in an order that changed with the heap from run to run, and the reduced
// system's sums with it (Seneca's nine photos gave two maps, a pixel apart).
class PoseBlock {
 public:
  PoseBlock(const BundleResult& b, const std::vector<std::array<double, 3>>& intr)
      : n_(b.cameras.size()), v_(6 * n_ + 3 * intr.size() + 1) {
    for (size_t i = 0; i < n_; ++i) {
      std::copy_n(b.cameras[i].angle_axis.data(), 3, angle_axis(i));
      std::copy_n(b.cameras[i].center.data(), 3, center(i));
    }
    for (size_t k = 0; k < intr.size(); ++k) std::copy_n(intr[k].data(), 3, intrinsics(k));
    *ground_z() = b.ground_z_m;
  }
  double* angle_axis(size_t i) { return &v_[6 * i]; }
  double* center(size_t i) { return &v_[6 * i + 3]; }
  double* intrinsics(size_t k) { return &v_[6 * n_ + 3 * k]; }
  double* ground_z() { return &v_.back(); }
  void CopyOut(BundleResult* b, std::vector<std::array<double, 3>>* intr) {
    for (size_t i = 0; i < n_; ++i) {
      std::copy_n(angle_axis(i), 3, b->cameras[i].angle_axis.data());
      std::copy_n(center(i), 3, b->cameras[i].center.data());
    }
    for (size_t k = 0; k < intr->size(); ++k) std::copy_n(intrinsics(k), 3, (*intr)[k].data());
    b->ground_z_m = *ground_z();
  }

 private:
  size_t n_;
  std::vector<double> v_;
};

// Every tie point's views (in the second pass only those still `active`)
// and, with free heights, each point's height prior, in the order Ceres
// has always been given them. Returns the observations there are.
size_t AddTiePoints(const std::vector<PhotoFeatures>& features, const BundleResult& b,
                    bool free_heights, const std::vector<char>* active, ceres::LossFunction* loss,
                    PoseBlock* x, std::vector<Track>* tracks, std::vector<int>* obs_count,
                    ceres::Problem* problem) {
  size_t obs_index = 0;
  for (Track& t : *tracks) {
    for (auto [p, i] : t.obs) {
      const bool keep = active == nullptr || (*active)[obs_index];
      ++obs_index;
      if (!keep) continue;
      const Intrinsics& in = b.intrinsics[b.cameras[p].intrinsics];
      const cv::Point2f pt = features[p].points[i];
      ceres::CostFunction* cost =
          free_heights
              ? static_cast<ceres::CostFunction*>(
                    new ceres::AutoDiffCostFunction<ReprojectionError<true>, 2, 3, 3, 3, 1, 3>(
                        new ReprojectionError<true>(pt.x, pt.y, in.aspect, in.cx, in.cy)))
              : new ceres::AutoDiffCostFunction<ReprojectionError<false>, 2, 3, 3, 3, 1, 2>(
                    new ReprojectionError<false>(pt.x, pt.y, in.aspect, in.cx, in.cy));
      problem->AddResidualBlock(cost, loss, x->angle_axis(p), x->center(p),
                                x->intrinsics(b.cameras[p].intrinsics), x->ground_z(), t.xyz);
      ++(*obs_count)[p];
    }
    if (free_heights && problem->HasParameterBlock(t.xyz)) {
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<PointHeightPrior, 1, 3>(new PointHeightPrior), nullptr,
          t.xyz);
    }
  }
  return obs_index;
}

// The ground control points' views, when they are used. Returns how many.
int AddGcps(const PhotoSet& set, const MosaicOptions& o, const BundleResult& b,
            ceres::LossFunction* loss, PoseBlock* x, ceres::Problem* problem) {
  if (!o.use_gcps) return 0;
  for (const GcpObservation& g : set.gcps) {
    const Intrinsics& in = b.intrinsics[b.cameras[g.photo].intrinsics];
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<GcpError, 2, 3, 3, 3>(
                                  new GcpError(g, in.aspect, in.cx, in.cy)),
                              loss, x->angle_axis(g.photo), x->center(g.photo),
                              x->intrinsics(b.cameras[g.photo].intrinsics));
  }
  return static_cast<int>(set.gcps.size());
}

// Each camera's geotag and tilt priors, each camera model's focal prior.
void AddPriors(const PhotoSet& set, const MosaicOptions& o, const BundleResult& b,
               size_t intrinsics, PoseBlock* x, ceres::Problem* problem) {
  for (size_t i = 0; i < set.photos.size(); ++i) {
    const Photo& photo = set.photos[i];
    problem->AddResidualBlock(
        new ceres::AutoDiffCostFunction<GpsPrior, 3, 3>(new GpsPrior(
            Eigen::Vector3d(photo.gps.x(), photo.gps.y(), b.cameras[i].altitude_prior_m),
            o.gps_sigma_m, photo.has_altitude ? o.gps_vertical_sigma_m : 0.0)),
        nullptr, x->center(i));
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<TiltPrior, 2, 3>(new TiltPrior),
                              nullptr, x->angle_axis(i));
  }
  for (size_t k = 0; k < intrinsics; ++k) {
    if (!problem->HasParameterBlock(x->intrinsics(k))) continue;
    problem->AddResidualBlock(
        new ceres::AutoDiffCostFunction<FocalPrior, 1, 3>(new FocalPrior(b.intrinsics[k].f)),
        nullptr, x->intrinsics(k));
  }
}

// Sparse Schur with the ground points eliminated first (telling Ceres so
// spares it the search for an independent set), on one thread so that the
// Schur sums come in one order.
ceres::Solver::Options SolverOptions(const MosaicOptions& o, std::vector<Track>* tracks,
                                     const ceres::Problem& problem) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_SCHUR;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (Track& t : *tracks) {
    if (problem.HasParameterBlock(t.xyz)) ordering->AddElementToGroup(t.xyz, 0);
  }
  std::vector<double*> blocks;
  problem.GetParameterBlocks(&blocks);
  for (double* p : blocks) {
    if (!ordering->IsMember(p)) ordering->AddElementToGroup(p, 1);
  }
  so.linear_solver_ordering = ordering;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = 1;
  so.function_tolerance = 1e-7;
  so.logging_type = ceres::SILENT;
  return so;
}

// The reprojection RMS and sigma of the active observations; after the
// first pass those beyond kOutlierPx are made inactive first.
void MeasureResiduals(const std::vector<PhotoFeatures>& features, bool free_heights, int pass,
                      const std::vector<std::array<double, 3>>& intr,
                      const std::vector<Track>& tracks, std::vector<char>* active,
                      BundleResult* result) {
  BundleResult& b = *result;
  double sq = 0;
  int cnt = 0;
  long long unknowns = 0;  // of the tie points seen
  size_t oi = 0;
  for (const Track& t : tracks) {
    const int before = cnt;
    for (auto [p, i] : t.obs) {
      const size_t here = oi++;
      if (!(*active)[here]) continue;
      const CameraEstimate& cam = b.cameras[p];
      const Intrinsics& in = b.intrinsics[cam.intrinsics];
      const double world[3] = {t.xyz[0], t.xyz[1], b.ground_z_m + t.xyz[2]};
      double px[2];
      ProjectToPixel(cam.angle_axis.data(), cam.center.data(), intr[cam.intrinsics].data(),
                     in.aspect, in.cx, in.cy, world, px);
      const cv::Point2f pt = features[p].points[i];
      const double e2 = (px[0] - pt.x) * (px[0] - pt.x) + (px[1] - pt.y) * (px[1] - pt.y);
      if (pass == 0 && e2 > kOutlierPx * kOutlierPx) {
        (*active)[here] = 0;
        continue;
      }
      sq += e2;
      ++cnt;
    }
    if (cnt > before) unknowns += free_heights ? 3 : 2;
  }
  b.reprojection_rms_px = cnt ? std::sqrt(sq / cnt) : 0.0;
  // Per degree of freedom: a free height fits some of the noise too.
  const double dof = 2.0 * cnt - static_cast<double>(unknowns);
  b.reprojection_sigma_px = dof > 0 ? std::sqrt(sq / dof) : 0.0;
  b.observations = cnt;
}

}  // namespace

// Two Ceres passes: all observations, then without those beyond kOutlierPx.
// The tie points on the plane, or with `free_heights` each at its own
// height (pulled towards the plane by PointHeightPrior).
void Solve(const PhotoSet& set, const std::vector<PhotoFeatures>& features,
           const MosaicOptions& o, bool free_heights, std::vector<Track>* tracks,
           std::vector<std::array<double, 3>>* intrinsics, BundleResult* result) {
  BundleResult& b = *result;
  std::vector<std::array<double, 3>>& intr = *intrinsics;
  const int n = static_cast<int>(set.photos.size());
  std::vector<char> active;
  for (int pass = 0; pass < 2; ++pass) {
    ReleaseFreedMemory();  // the last pass's problem and solver
    // One loss for every observation (it holds no state): a separate one
    // each was 4.7 million small allocations at 10 000 photos.
    ceres::HuberLoss huber(kHuberPx);
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    PoseBlock x(b, intr);
    std::vector<int> obs_count(n, 0);
    const size_t observations = AddTiePoints(features, b, free_heights, pass == 0 ? nullptr : &active,
                                             &huber, &x, tracks, &obs_count, &problem);
    b.gcp_observations = AddGcps(set, o, b, &huber, &x, &problem);
    AddPriors(set, o, b, intr.size(), &x, &problem);
    ceres::Solver::Summary summary;
    ceres::Solve(SolverOptions(o, tracks, problem), &problem, &summary);
    x.CopyOut(&b, &intr);
    b.iterations += static_cast<int>(summary.iterations.size());
    for (int i = 0; i < n; ++i) b.cameras[i].observations = obs_count[i];
    for (size_t k = 0; k < intr.size(); ++k) {
      b.intrinsics[k].k1 = intr[k][1];
      b.intrinsics[k].k2 = intr[k][2];
    }
    if (pass == 0) active.assign(observations, 1);
    MeasureResiduals(features, free_heights, pass, intr, *tracks, &active, &b);
  }
}

// The tie points off the plane: the block adjusted once more from the
// plane's solution with each point's height free, kept when its error per
// degree of freedom (a free height fits some of the points' noise too) is
// at most kFreeHeightsBetter of the plane's. Relief the plane cannot hold
// otherwise bends the poses: Seneca's fields (1.5 m of relief) reproject
// at 0.74 px instead of 1.27; Belmonte's flat vineyard keeps the plane.
void FreeTheHeights(const PhotoSet& set, const std::vector<PhotoFeatures>& features,
                    const MosaicOptions& o, std::vector<Track>* tracks,
                    std::vector<std::array<double, 3>>* intr, BundleResult* b) {
  const BundleResult plane = *b;
  const std::vector<std::array<double, 3>> plane_intr = *intr;
  std::vector<std::array<double, 3>> plane_points(tracks->size());
  for (size_t k = 0; k < tracks->size(); ++k) {
    std::copy_n((*tracks)[k].xyz, 3, plane_points[k].data());
  }
  Solve(set, features, o, true, tracks, intr, b);
  const double free_sigma = b->reprojection_sigma_px;
  b->free_heights = free_sigma <= kFreeHeightsBetter * plane.reprojection_sigma_px;
  if (!b->free_heights) {
    *b = plane;
    *intr = plane_intr;
    for (size_t k = 0; k < tracks->size(); ++k) {
      std::copy_n(plane_points[k].data(), 3, (*tracks)[k].xyz);
    }
  }
  b->free_heights_sigma_px = free_sigma;
  b->plane_sigma_px = plane.reprojection_sigma_px;
}

}  // namespace fleetmap::imaging::bundle
