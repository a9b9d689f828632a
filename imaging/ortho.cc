#include "imaging/ortho.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <gdal_priv.h>
#include <memory>
#include <ogr_spatialref.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "imaging/gdal_output.h"
#include "imaging/projection.h"
#include "mission/error.h"
#include "mission/stopwatch.h"

namespace fleetmap::imaging {
namespace {

constexpr int kGridStep = 16;  // projections are exact every 16 px, bilinear between



struct Footprint {
  double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
};

Footprint FootprintOf(const BundleResult& b, int c) {
  const Intrinsics& in = b.intrinsics[b.cameras[c].intrinsics];
  Footprint f;
  for (int k = 0; k <= 8; ++k) {
    const double t = k / 8.0;
    for (auto [u, v] : {std::pair{t * in.width, 0.0}, {t * in.width, 1.0 * in.height},
                        {0.0, t * in.height}, {1.0 * in.width, t * in.height}}) {
      const Eigen::Vector2d g = BackProject(b, c, u, v);
      if (!std::isfinite(g.x())) continue;
      f.minx = std::min(f.minx, g.x());
      f.maxx = std::max(f.maxx, g.x());
      f.miny = std::min(f.miny, g.y());
      f.maxy = std::max(f.maxy, g.y());
    }
  }
  return f;
}

bool ProjectGround(const BundleResult& b, int c, double x, double y, double* u, double* v) {
  const CameraEstimate& cam = b.cameras[c];
  const Intrinsics& in = b.intrinsics[cam.intrinsics];
  const double intr[3] = {in.f, in.k1, in.k2};
  const double world[3] = {x, y, b.ground_z_m};
  double px[2];
  if (!ProjectToPixel(cam.angle_axis.data(), cam.center.data(), intr, in.aspect, in.cx, in.cy,
                      world, px)) {
    return false;
  }
  *u = px[0];
  *v = px[1];
  return true;
}

// Node (i, j) of `nodes` is pixel (i kGridStep, j kGridStep) of the block;
// the pixels between are bilinear in the four nodes around them.
void UpsampleNodes(const cv::Mat& nodes, int width, int height, cv::Mat* out) {
  out->create(height, width, CV_32F);
  constexpr float kInv = 1.0f / kGridStep;
  for (int y = 0; y < height; ++y) {
    const int j = y / kGridStep;
    const float ay = (y - j * kGridStep) * kInv;
    const float* n0 = nodes.ptr<float>(j);
    const float* n1 = nodes.ptr<float>(j + 1);
    float* row = out->ptr<float>(y);
    for (int x = 0; x < width; ++x) {
      const int i = x / kGridStep;
      const float ax = (x - i * kGridStep) * kInv;
      row[x] = (n0[i] * (1 - ax) + n0[i + 1] * ax) * (1 - ay) + (n1[i] * (1 - ax) + n1[i + 1] * ax) * ay;
    }
  }
}

// Bilinear sample at continuous pixel coordinates (corner convention).
inline bool Bilinear(const cv::Mat& img, double u, double v, cv::Vec3f* out) {
  const double x = u - 0.5, y = v - 0.5;
  if (x < 0 || y < 0 || x > img.cols - 1.001 || y > img.rows - 1.001) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const cv::Vec3b* r0 = img.ptr<cv::Vec3b>(y0) + x0;
  const cv::Vec3b* r1 = img.ptr<cv::Vec3b>(y0 + 1) + x0;
  for (int c = 0; c < 3; ++c) {
    (*out)[c] = (r0[0][c] * (1 - ax) + r0[1][c] * ax) * (1 - ay) +
                (r1[0][c] * (1 - ax) + r1[1][c] * ax) * ay;
  }
  return true;
}

struct BlockContext {
  const BundleResult& b;
  const OrthoResult& ortho;
  const std::vector<int>& used;
  const std::vector<Footprint>& foot;
  const std::vector<mission::Polygon>& area;
  double feather_m;
};

// One output block: the photos that see it, nearest nadir wins, feathered
// across seams, exposure-compensated; coverage counts and seam samples.
void ComposeBlock(const BlockContext& ctx, PhotoCache& cache, int bx, int by, int bw, int bh,
                  cv::Mat* pixels, long long* inside, long long* covered,
                  std::vector<SeamSample>* seams) {
  const BundleResult& b = ctx.b;
  const double gsd = ctx.ortho.gsd_m;
  const double feather = std::max(ctx.feather_m, 1e-6);
  const double x0 = ctx.ortho.origin_x + bx * gsd, y0 = ctx.ortho.origin_y - by * gsd;
  const double x1 = x0 + bw * gsd, y1 = y0 - bh * gsd;
  // Photos that can see this block, with their maps.
  struct Cand {
    int c;
    cv::Mat u, v, score;
  };
  std::vector<Cand> cands;
  const int gw = bw / kGridStep + 2, gh = bh / kGridStep + 2;
  for (int c : ctx.used) {
    const Footprint& f = ctx.foot[c];
    if (f.maxx < x0 || f.minx > x1 || f.maxy < y1 || f.miny > y0) continue;
    Cand cd;
    cd.c = c;
    cv::Mat gu(gh, gw, CV_32F), gv(gh, gw, CV_32F), gs(gh, gw, CV_32F);
    for (int j = 0; j < gh; ++j) {
      for (int i = 0; i < gw; ++i) {
        const double x = x0 + (i * kGridStep + 0.5) * gsd, y = y0 - (j * kGridStep + 0.5) * gsd;
        double u = -1e6, v = -1e6;
        ProjectGround(b, c, x, y, &u, &v);
        gu.at<float>(j, i) = static_cast<float>(u);
        gv.at<float>(j, i) = static_cast<float>(v);
        gs.at<float>(j, i) = static_cast<float>(
            std::hypot(x - b.cameras[c].center.x(), y - b.cameras[c].center.y()));
      }
    }
    // Exact at the grid nodes, bilinear between (the maps are smooth).
    UpsampleNodes(gu, bw, bh, &cd.u);
    UpsampleNodes(gv, bw, bh, &cd.v);
    UpsampleNodes(gs, bw, bh, &cd.score);
    cands.push_back(std::move(cd));
  }
  cv::Mat& block = *pixels;
  block.create(bh, bw, CV_8UC4);
  block.setTo(cv::Scalar(0, 0, 0, 0));
  cv::Mat mask;
  if (!ctx.area.empty()) {
    mask = cv::Mat::zeros(bh, bw, CV_8U);
    for (const mission::Polygon& p : ctx.area) {
      std::vector<std::vector<cv::Point>> rings;
      auto add = [&](const mission::Ring& ring) {
        std::vector<cv::Point> pts;
        for (const mission::Utm& q : ring) {
          pts.emplace_back(static_cast<int>(std::lround((q.x() - x0) / gsd * 16)),
                           static_cast<int>(std::lround((y0 - q.y()) / gsd * 16)));
        }
        rings.push_back(pts);
      };
      add(p.outer);
      for (const mission::Ring& h : p.holes) add(h);
      cv::fillPoly(mask, rings, cv::Scalar(255), cv::LINE_8, 4);
    }
  }
  std::vector<std::shared_ptr<const cv::Mat>> images(cands.size());
  for (size_t k = 0; k < cands.size(); ++k) images[k] = cache.Get(cands[k].c);
  long long seam_hits = 0;
  for (int y = 0; y < bh; ++y) {
    cv::Vec4b* out = block.ptr<cv::Vec4b>(y);
    for (int x = 0; x < bw; ++x) {
      int best = -1, second = -1;
      float s1 = 1e30f, s2 = 1e30f;
      for (size_t k = 0; k < cands.size(); ++k) {
        const float u = cands[k].u.at<float>(y, x), v = cands[k].v.at<float>(y, x);
        if (u < 1.0f || v < 1.0f || u > images[k]->cols - 1.0f || v > images[k]->rows - 1.0f) {
          continue;
        }
        const float s = cands[k].score.at<float>(y, x);
        if (s < s1) {
          s2 = s1;
          second = best;
          s1 = s;
          best = static_cast<int>(k);
        } else if (s < s2) {
          s2 = s;
          second = static_cast<int>(k);
        }
      }
      if (best < 0) continue;
      cv::Vec3f c1;
      Bilinear(*images[best], cands[best].u.at<float>(y, x), cands[best].v.at<float>(y, x), &c1);
      const cv::Vec3d& g1 = ctx.ortho.gains[cands[best].c];
      cv::Vec3f col(static_cast<float>(c1[0] * g1[0]), static_cast<float>(c1[1] * g1[1]),
                    static_cast<float>(c1[2] * g1[2]));
      if (second >= 0 && s2 - s1 < feather) {
        const float w1 = static_cast<float>(0.5 + 0.5 * (s2 - s1) / feather);
        cv::Vec3f c2;
        Bilinear(*images[second], cands[second].u.at<float>(y, x),
                 cands[second].v.at<float>(y, x), &c2);
        const cv::Vec3d& g2 = ctx.ortho.gains[cands[second].c];
        for (int ch = 0; ch < 3; ++ch) {
          col[ch] = w1 * col[ch] + (1 - w1) * static_cast<float>(c2[ch] * g2[ch]);
        }
        if (s2 - s1 < 2 * gsd && (++seam_hits % 97) == 0) {
          seams->push_back({Eigen::Vector2d(x0 + (x + 0.5) * gsd, y0 - (y + 0.5) * gsd),
                             cands[best].c, cands[second].c});
        }
      }
      out[x] = cv::Vec4b(cv::saturate_cast<uchar>(col[0]), cv::saturate_cast<uchar>(col[1]),
                         cv::saturate_cast<uchar>(col[2]), 255);
    }
  }
  if (!ctx.area.empty()) {
    *inside += cv::countNonZero(mask);
    cv::Mat alpha;
    cv::extractChannel(block, alpha, 3);
    cv::Mat both;
    cv::bitwise_and(alpha, mask, both);
    *covered += cv::countNonZero(both);
  } else {
    *inside += static_cast<long long>(bw) * bh;
    cv::Mat alpha;
    cv::extractChannel(block, alpha, 3);
    *covered += cv::countNonZero(alpha);
  }
}

}  // namespace

PhotoCache::PhotoCache(const PhotoSet& set, double budget_mb)
    : set_(set),
      budget_(static_cast<long long>(budget_mb * 1048576.0)),
      images_(set.photos.size()),
      last_use_(set.photos.size(), 0) {}

std::shared_ptr<const cv::Mat> PhotoCache::Get(int photo) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_use_[photo] = ++clock_;
    if (images_[photo]) return images_[photo];
  }
  // Decode outside the lock so that two threads decode two photos at once.
  const auto t0 = std::chrono::steady_clock::now();
  auto image = std::make_shared<const cv::Mat>(
      cv::imread(set_.photos[photo].path.string(), cv::IMREAD_COLOR));
  const double took = SecondsSince(t0);
  std::lock_guard<std::mutex> lock(mutex_);
  if (images_[photo]) return images_[photo];  // another thread was faster
  decode_time_s_ += took;
  ++decodes_;
  images_[photo] = image;
  bytes_ += static_cast<long long>(image->total() * image->elemSize());
  while (bytes_ > budget_) {
    int oldest = -1;
    for (size_t i = 0; i < images_.size(); ++i) {
      if (static_cast<int>(i) == photo || !images_[i]) continue;
      if (oldest < 0 || last_use_[i] < last_use_[oldest]) oldest = static_cast<int>(i);
    }
    if (oldest < 0) break;
    bytes_ -= static_cast<long long>(images_[oldest]->total() * images_[oldest]->elemSize());
    images_[oldest].reset();
  }
  peak_bytes_ = std::max(peak_bytes_, bytes_);
  return image;
}

bool SampleGround(const BundleResult& b, const cv::Mat& image, int c, const Eigen::Vector2d& g,
                  cv::Vec3f* bgr) {
  double u, v;
  if (image.empty() || !ProjectGround(b, c, g.x(), g.y(), &u, &v)) return false;
  return Bilinear(image, u, v, bgr);
}

std::vector<cv::Vec3d> ExposureGains(const PhotoSet& set, const BundleResult& b,
                                     const std::vector<PhotoPair>& pairs) {
  const int n = static_cast<int>(set.photos.size());
  // Small copies are enough for mean colours (the JPEG decoder scales by 8).
  std::vector<cv::Mat> small(n);
  cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      if (b.cameras[i].registered) {
        small[i] = cv::imread(set.photos[i].path.string(), cv::IMREAD_REDUCED_COLOR_8);
      }
    }
  });
  auto sample = [&](int c, const Eigen::Vector2d& g, cv::Vec3f* out) {
    double u, v;
    if (small[c].empty() || !ProjectGround(b, c, g.x(), g.y(), &u, &v)) return false;
    const double sx = static_cast<double>(small[c].cols) / set.photos[c].width_px;
    const double sy = static_cast<double>(small[c].rows) / set.photos[c].height_px;
    return Bilinear(small[c], u * sx, v * sy, out);
  };
  // Normal equations of sum N_ij (g_i m_ij - g_j m_ji)^2 / sn^2 + sum (1 - g_i)^2 / sg^2
  // per channel (OpenCV's GainCompensator model).
  constexpr double kSigmaN = 10.0, kSigmaG = 0.1;
  std::vector<cv::Vec3d> gains(n, cv::Vec3d(1, 1, 1));
  cv::Mat a[3], rhs[3];
  for (int ch = 0; ch < 3; ++ch) {
    a[ch] = cv::Mat::zeros(n, n, CV_64F);
    rhs[ch] = cv::Mat::zeros(n, 1, CV_64F);
  }
  for (const PhotoPair& pr : pairs) {
    if (!b.cameras[pr.a].registered || !b.cameras[pr.b].registered) continue;
    const Intrinsics& in = b.intrinsics[b.cameras[pr.a].intrinsics];
    cv::Vec3d ma(0, 0, 0), mb(0, 0, 0);
    int count = 0;
    for (int i = 1; i < 16; ++i) {
      for (int j = 1; j < 16; ++j) {
        const Eigen::Vector2d g = BackProject(b, pr.a, in.width * i / 16.0, in.height * j / 16.0);
        cv::Vec3f ca, cb;
        if (!std::isfinite(g.x()) || !sample(pr.a, g, &ca) || !sample(pr.b, g, &cb)) continue;
        ma += cv::Vec3d(ca);
        mb += cv::Vec3d(cb);
        ++count;
      }
    }
    if (count < 10) continue;
    ma /= count;
    mb /= count;
    for (int ch = 0; ch < 3; ++ch) {
      const double w = count / (kSigmaN * kSigmaN);
      a[ch].at<double>(pr.a, pr.a) += w * ma[ch] * ma[ch];
      a[ch].at<double>(pr.b, pr.b) += w * mb[ch] * mb[ch];
      a[ch].at<double>(pr.a, pr.b) -= w * ma[ch] * mb[ch];
      a[ch].at<double>(pr.b, pr.a) -= w * ma[ch] * mb[ch];
    }
  }
  for (int ch = 0; ch < 3; ++ch) {
    for (int i = 0; i < n; ++i) {
      a[ch].at<double>(i, i) += 1.0 / (kSigmaG * kSigmaG);
      rhs[ch].at<double>(i) = 1.0 / (kSigmaG * kSigmaG);
    }
    cv::Mat x;
    cv::solve(a[ch], rhs[ch], x, cv::DECOMP_CHOLESKY);
    for (int i = 0; i < n; ++i) gains[i][ch] = std::clamp(x.at<double>(i), 0.5, 2.0);
  }
  return gains;
}

OrthoResult WriteOrthomosaic(const PhotoSet& set, const BundleResult& b,
                             const std::vector<PhotoPair>& pairs, const MosaicOptions& o,
                             PhotoCache& cache, const std::optional<mission::Box>& clip,
                             const std::vector<mission::Polygon>& area, int epsg,
                             const std::filesystem::path& path, const ProgressFn& progress) {
  OrthoResult r;
  const int n = static_cast<int>(set.photos.size());
  std::vector<int> used;
  std::vector<double> gsds;
  std::vector<Footprint> foot(n);
  Footprint all;
  for (int c = 0; c < n; ++c) {
    if (!b.cameras[c].registered) continue;
    foot[c] = FootprintOf(b, c);
    if (foot[c].minx > foot[c].maxx) continue;
    used.push_back(c);
    const Intrinsics& in = b.intrinsics[b.cameras[c].intrinsics];
    gsds.push_back((b.cameras[c].center.z() - b.ground_z_m) / in.f);
    all.minx = std::min(all.minx, foot[c].minx);
    all.miny = std::min(all.miny, foot[c].miny);
    all.maxx = std::max(all.maxx, foot[c].maxx);
    all.maxy = std::max(all.maxy, foot[c].maxy);
  }
  if (used.size() < 2) {
    throw Error("mosaic", "fewer than 2 photos were registered; nothing to mosaic", 4);
  }
  r.photos_used = static_cast<int>(used.size());
  std::sort(gsds.begin(), gsds.end());
  r.gsd_m = o.gsd_m > 0 ? o.gsd_m : gsds[gsds.size() / 2];
  if (clip) {
    all.minx = std::max(all.minx, clip->min.x());
    all.miny = std::max(all.miny, clip->min.y());
    all.maxx = std::min(all.maxx, clip->max.x());
    all.maxy = std::min(all.maxy, clip->max.y());
  }
  const double gsd = r.gsd_m;
  r.origin_x = std::floor(all.minx / gsd) * gsd;
  r.origin_y = std::ceil(all.maxy / gsd) * gsd;
  r.width_px = static_cast<int>(std::ceil((all.maxx - r.origin_x) / gsd));
  r.height_px = static_cast<int>(std::ceil((r.origin_y - all.miny) / gsd));
  r.gains = o.exposure_compensation ? ExposureGains(set, b, pairs)
                                    : std::vector<cv::Vec3d>(n, cv::Vec3d(1, 1, 1));

  GDALAllRegister();
  const ScopedGdalCacheLimit cache_limit(256ll << 20);
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path tmp = path.parent_path() / ("." + path.filename().string() + ".blocks.tif");
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  CPLStringList topt;
  topt.SetNameValue("TILED", "YES");
  topt.SetNameValue("BLOCKXSIZE", std::to_string(o.block_px).c_str());
  topt.SetNameValue("BLOCKYSIZE", std::to_string(o.block_px).c_str());
  topt.SetNameValue("BIGTIFF", "IF_SAFER");
  topt.SetNameValue("PHOTOMETRIC", "RGB");
  topt.SetNameValue("ALPHA", "YES");
  CPLErrorReset();
  std::unique_ptr<GDALDataset> ds(
      gtiff->Create(tmp.c_str(), r.width_px, r.height_px, 4, GDT_Byte, topt.List()));
  if (!ds) FailRaster(tmp, "cannot create the mosaic");
  double gt[6] = {r.origin_x, gsd, 0, r.origin_y, 0, -gsd};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  ds->SetSpatialRef(&srs);

  const int bs = o.block_px;
  struct Block {
    int x = 0, y = 0;
    cv::Mat pixels;  // BGRA
    long long inside = 0, covered = 0;
    std::vector<SeamSample> seams;
  };
  const BlockContext ctx{b, r, used, foot, area, o.feather_m};
  long long inside = 0, covered = 0;
  for (int by = 0; by < r.height_px; by += bs) {
    // A row of blocks in parallel, written in order: deterministic.
    std::vector<Block> row;
    for (int bx = 0; bx < r.width_px; bx += bs) row.push_back({bx, by, {}, 0, 0, {}});
    cv::parallel_for_(cv::Range(0, static_cast<int>(row.size())), [&](const cv::Range& range) {
      for (int k = range.start; k < range.end; ++k) {
        Block& blk = row[k];
        ComposeBlock(ctx, cache, blk.x, blk.y, std::min(bs, r.width_px - blk.x),
                     std::min(bs, r.height_px - blk.y), &blk.pixels, &blk.inside, &blk.covered,
                     &blk.seams);
      }
    });
    for (Block& blk : row) {
      inside += blk.inside;
      covered += blk.covered;
      r.seams.insert(r.seams.end(), blk.seams.begin(), blk.seams.end());
      int bands[4] = {3, 2, 1, 4};  // BGRA -> RGBA
      if (ds->RasterIO(GF_Write, blk.x, blk.y, blk.pixels.cols, blk.pixels.rows, blk.pixels.data,
                       blk.pixels.cols, blk.pixels.rows, GDT_Byte, 4, bands, 4,
                       static_cast<GSpacing>(blk.pixels.step[0]), 1, nullptr) != CE_None) {
        FailRaster(tmp, "cannot write a block");
      }
    }
    if (progress) progress(std::min(by + bs, r.height_px), r.height_px);
  }
  r.coverage_pct = inside > 0 ? 100.0 * covered / inside : 0.0;
  ds->FlushCache();
  r.compose_time_s = SecondsSince(t0);

  // The Cloud Optimized GeoTIFF, with overviews.
  const auto t1 = std::chrono::steady_clock::now();
  GDALDriver* cog = GetGDALDriverManager()->GetDriverByName("COG");
  if (!cog) FailRaster(path, "GDAL has no COG driver");
  CPLStringList copt;
  copt.SetNameValue("COMPRESS", o.compress.c_str());
  if (o.compress != "NONE") copt.SetNameValue("PREDICTOR", "YES");
  if (o.compress == "DEFLATE") copt.SetNameValue("LEVEL", "1");
  copt.SetNameValue("BLOCKSIZE", std::to_string(o.block_px).c_str());
  copt.SetNameValue("BIGTIFF", "IF_SAFER");
  copt.SetNameValue("NUM_THREADS", "ALL_CPUS");
  copt.SetNameValue("OVERVIEW_RESAMPLING", "AVERAGE");
  CPLErrorReset();
  std::unique_ptr<GDALDataset> out(
      cog->CreateCopy(path.c_str(), ds.get(), FALSE, copt.List(), nullptr, nullptr));
  if (!out || CPLGetLastErrorType() >= CE_Failure) {
    // The block file stays until the error is worded (a full disk is seen
    // as one); the staged map folder, and it with it, goes with the error.
    out.reset();
    ds.reset();
    FailRaster(path, "cannot write the Cloud Optimized GeoTIFF");
  }
  out.reset();
  ds.reset();
  std::filesystem::remove(tmp);
  r.cog_time_s = SecondsSince(t1);
  return r;
}

}  // namespace fleetmap::imaging
