#include "imaging/mosaic/bundle/ground_surface.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "imaging/gdal_output.h"
#include "imaging/mosaic/median.h"
#include "core/text_format.h"

namespace fleetmap::imaging {
namespace {

constexpr double kMaxRmsPx = 2.0;         // a tie point that reprojects worse is dropped
constexpr double kMaxSigmaOfHeight = 0.02;  // height's sigma, of the height above the ground
constexpr double kNodeNoiseM = 0.05;      // floor of a tie point's height sigma, m
constexpr double kSmoothing = 1.0;        // second differences against the data, per node
constexpr int kMinPoints = 50;            // fewer: the plane

// A tie point's position refined on its views, the adjusted poses fixed.
struct Refined {
  Eigen::Vector3d x;
  double rms_px = 0, sigma_z_m = 0;
  bool ok = false;
};

// Gauss-Newton on the reprojection errors of `x` in the views of `tp`,
// over its first `free` coordinates (2: x and y at the given height; 3:
// the height too). The height's sigma is for 1 px of image noise.
Refined Refine(const BundleResult& b, const TiePoint& tp, Eigen::Vector3d x, int free) {
  const int m = static_cast<int>(tp.seen.size());
  auto residuals = [&](const Eigen::Vector3d& p, Eigen::VectorXd* r) {
    r->resize(2 * m);
    for (int k = 0; k < m; ++k) {
      double u, v;
      if (!ProjectPoint(b, tp.seen[k].first, p, &u, &v)) return false;
      (*r)(2 * k) = u - tp.seen[k].second.x();
      (*r)(2 * k + 1) = v - tp.seen[k].second.y();
    }
    return true;
  };
  Refined out;
  Eigen::VectorXd r, rp;
  Eigen::MatrixXd j(2 * m, free), h;
  constexpr double kStepM = 1e-4;
  for (int it = 0; it < 10; ++it) {
    if (!residuals(x, &r)) return out;
    for (int d = 0; d < free; ++d) {
      Eigen::Vector3d xp = x;
      xp[d] += kStepM;
      if (!residuals(xp, &rp)) return out;
      j.col(d) = (rp - r) / kStepM;
    }
    h = j.transpose() * j;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(h);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12)) return out;
    const Eigen::VectorXd step = -ldlt.solve(j.transpose() * r);
    x.head(free) += step;
    if (step.norm() < 1e-6) break;
  }
  if (!residuals(x, &r)) return out;
  out.x = x;
  out.rms_px = std::sqrt(r.squaredNorm() / (2.0 * m));
  out.sigma_z_m = free == 3 ? std::sqrt(std::max(0.0, h.inverse()(2, 2))) : 0.0;
  out.ok = std::isfinite(out.rms_px);
  return out;
}

// The tie point in 3-D, without its worst view when that reprojects badly
// and two others remain; !ok when it stays bad or its height is uncertain.
Refined Triangulate(const BundleResult& b, TiePoint tp) {
  const Eigen::Vector3d start(tp.xy.x(), tp.xy.y(), b.ground_z_m);
  Refined t = Refine(b, tp, start, 3);
  if (t.ok && t.rms_px > kMaxRmsPx && tp.seen.size() >= 3) {
    size_t worst = 0;
    double worst_e = -1;
    for (size_t k = 0; k < tp.seen.size(); ++k) {
      double u, v;
      if (!ProjectPoint(b, tp.seen[k].first, t.x, &u, &v)) continue;
      const double e = std::hypot(u - tp.seen[k].second.x(), v - tp.seen[k].second.y());
      if (e > worst_e) worst_e = e, worst = k;
    }
    tp.seen.erase(tp.seen.begin() + static_cast<long>(worst));
    t = Refine(b, tp, start, 3);
  }
  const double height = b.cameras[tp.seen[0].first].center.z() - b.ground_z_m;
  if (!t.ok || t.rms_px > kMaxRmsPx || t.sigma_z_m > kMaxSigmaOfHeight * height ||
      std::fabs(t.x.z() - b.ground_z_m) > 0.5 * height) {
    t.ok = false;
  }
  return t;
}

// The grid over the points, about four points a cell.
GroundSurface GridOver(const std::vector<Eigen::Vector3d>& pts) {
  double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
  for (const Eigen::Vector3d& p : pts) {
    minx = std::min(minx, p.x()), maxx = std::max(maxx, p.x());
    miny = std::min(miny, p.y()), maxy = std::max(maxy, p.y());
  }
  const double area = std::max(1.0, (maxx - minx) * (maxy - miny));
  GroundSurface s;
  s.spacing_m = std::clamp(std::sqrt(4.0 * area / pts.size()), 1.0, 25.0);
  while ((maxx - minx) / s.spacing_m * (maxy - miny) / s.spacing_m > 250000) s.spacing_m *= 1.5;
  s.origin_x = minx - s.spacing_m;
  s.origin_y = maxy + s.spacing_m;
  s.cols = static_cast<int>(std::ceil((maxx - minx) / s.spacing_m)) + 3;
  s.rows = static_cast<int>(std::ceil((maxy - miny) / s.spacing_m)) + 3;
  return s;
}

// Least squares: the bilinear surface through the weighted heights, with a
// second-difference penalty along the rows and the columns, and a faint
// pull towards `plane_z` that fixes nodes far from every point.
void Solve(const std::vector<Eigen::Vector3d>& pts, const std::vector<double>& w, double plane_z,
           GroundSurface* s) {
  const int n = s->cols * s->rows;
  std::vector<Eigen::Triplet<double>> tri;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  double wsum = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!(w[i] > 0)) continue;
    const double gx = (pts[i].x() - s->origin_x) / s->spacing_m;
    const double gy = (s->origin_y - pts[i].y()) / s->spacing_m;
    const int i0 = static_cast<int>(gx), j0 = static_cast<int>(gy);
    const double ax = gx - i0, ay = gy - j0;
    const int node[4] = {j0 * s->cols + i0, j0 * s->cols + i0 + 1, (j0 + 1) * s->cols + i0,
                         (j0 + 1) * s->cols + i0 + 1};
    const double c[4] = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
    for (int a = 0; a < 4; ++a) {
      rhs(node[a]) += w[i] * c[a] * pts[i].z();
      for (int d = 0; d < 4; ++d) tri.emplace_back(node[a], node[d], w[i] * c[a] * c[d]);
    }
    wsum += w[i];
  }
  const double lambda = kSmoothing * wsum / n, mu = 1e-6 * lambda;
  auto penalise = [&](int a, int m, int z) {
    const int k[3] = {a, m, z};
    const double c[3] = {1, -2, 1};
    for (int p = 0; p < 3; ++p) {
      for (int q = 0; q < 3; ++q) tri.emplace_back(k[p], k[q], lambda * c[p] * c[q]);
    }
  };
  for (int j = 0; j < s->rows; ++j) {
    for (int i = 0; i < s->cols; ++i) {
      const int k = j * s->cols + i;
      if (i > 0 && i + 1 < s->cols) penalise(k - 1, k, k + 1);
      if (j > 0 && j + 1 < s->rows) penalise(k - s->cols, k, k + s->cols);
      tri.emplace_back(k, k, mu);
      rhs(k) += mu * plane_z;
    }
  }
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(tri.begin(), tri.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(m);
  const Eigen::VectorXd z = solver.solve(rhs);
  s->z.assign(z.data(), z.data() + n);
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

// The RMS reprojection error of the tie points with their heights from
// `height` (x and y refined at that height).
template <typename HeightFn>
double RmsAt(const BundleResult& b, const std::vector<const TiePoint*>& tps,
             const std::vector<Eigen::Vector3d>& pts, HeightFn height) {
  double sq = 0;
  long long count = 0;
  for (size_t i = 0; i < tps.size(); ++i) {
    const Eigen::Vector3d start(pts[i].x(), pts[i].y(), height(pts[i].x(), pts[i].y()));
    const Refined r = Refine(b, *tps[i], start, 2);
    if (!r.ok) continue;
    sq += r.rms_px * r.rms_px * 2.0 * tps[i]->seen.size();
    count += 2 * static_cast<long long>(tps[i]->seen.size());
  }
  return count ? std::sqrt(sq / count) : 0.0;
}

}  // namespace

double GroundSurface::HeightAt(double x, double y) const {
  const double gx = std::clamp((x - origin_x) / spacing_m, 0.0, cols - 1.000001);
  const double gy = std::clamp((origin_y - y) / spacing_m, 0.0, rows - 1.000001);
  const int i = static_cast<int>(gx), j = static_cast<int>(gy);
  const double ax = gx - i, ay = gy - j;
  const double* r0 = &z[static_cast<size_t>(j) * cols + i];
  const double* r1 = r0 + cols;
  return (r0[0] * (1 - ax) + r0[1] * ax) * (1 - ay) + (r1[0] * (1 - ax) + r1[1] * ax) * ay;
}

SurfaceFit FitGroundSurface(const BundleResult& b, GroundChoice choice) {
  SurfaceFit f;
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> w;
  std::vector<const TiePoint*> tps;
  for (const TiePoint& tp : b.tie_points) {
    const Refined t = Triangulate(b, tp);
    if (!t.ok) continue;
    pts.push_back(t.x);
    w.push_back(1.0 / (t.sigma_z_m * t.sigma_z_m + kNodeNoiseM * kNodeNoiseM));
    tps.push_back(&tp);
  }
  f.points = static_cast<int>(pts.size());
  if (f.points < kMinPoints) {
    f.reason = "only " + std::to_string(f.points) + " tie points have a height: the plane";
    return f;
  }
  f.surface = GridOver(pts);
  Solve(pts, w, b.ground_z_m, &f.surface);
  // Again with robust weights: Huber beyond 2 sigmas of the residuals
  // (1.4826 MAD), none beyond 5 (a tree, a roof, a wrong match).
  std::vector<double> e(pts.size()), abs_e(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    e[i] = pts[i].z() - f.surface.HeightAt(pts[i].x(), pts[i].y());
    abs_e[i] = std::fabs(e[i]);
  }
  const double sigma = std::max(1e-3, 1.4826 * Median(abs_e));
  for (size_t i = 0; i < pts.size(); ++i) {
    w[i] = abs_e[i] > 5 * sigma ? 0.0 : w[i] * std::min(1.0, 2 * sigma / std::max(abs_e[i], 1e-9));
  }
  Solve(pts, w, b.ground_z_m, &f.surface);
  std::vector<double> at;
  for (const Eigen::Vector3d& p : pts) at.push_back(f.surface.HeightAt(p.x(), p.y()));
  f.relief_m = Percentile(at, 0.98) - Percentile(at, 0.02);
  f.plane_rms_px = RmsAt(b, tps, pts, [&](double, double) { return b.ground_z_m; });
  f.surface_rms_px =
      RmsAt(b, tps, pts, [&](double x, double y) { return f.surface.HeightAt(x, y); });
  const std::string both = Fixed(f.surface_rms_px, 3) + " px on the surface against " +
                           Fixed(f.plane_rms_px, 3) + " px on the plane";
  if (choice != GroundChoice::kAuto) {
    f.used = choice == GroundChoice::kSurface;
    f.reason = "as set (" + both + ")";
  } else {
    f.used = f.surface_rms_px < kSurfaceBetter * f.plane_rms_px;
    f.reason = "the tie points reproject " + std::string(f.used ? "better" : "no better") +
               " on it: " + both;
  }
  return f;
}

void WriteGroundSurface(const GroundSurface& s, int epsg, const std::string& compress,
                        const std::filesystem::path& path) {
  GDALAllRegister();
  const std::filesystem::path tmp =
      path.parent_path() / ("." + path.filename().string() + ".grid.tif");
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  std::unique_ptr<GDALDataset> ds(
      gtiff->Create(tmp.c_str(), s.cols, s.rows, 1, GDT_Float32, nullptr));
  if (!ds) FailRaster(tmp, "cannot create the ground surface");
  double gt[6] = {s.origin_x - s.spacing_m / 2, s.spacing_m, 0,
                  s.origin_y + s.spacing_m / 2, 0, -s.spacing_m};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  ds->SetSpatialRef(&srs);
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(NAN);
  band->SetDescription("ground altitude, m");
  std::vector<float> z(s.z.begin(), s.z.end());
  if (band->RasterIO(GF_Write, 0, 0, s.cols, s.rows, z.data(), s.cols, s.rows, GDT_Float32, 0, 0,
                     nullptr) != CE_None) {
    FailRaster(tmp, "cannot write the ground surface");
  }
  CopyToCog(std::move(ds), tmp, path, CogOptions(compress, 256, true),
            "cannot write the ground surface");
}

}  // namespace fleetmap::imaging
