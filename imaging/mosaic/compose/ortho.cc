#include "imaging/mosaic/compose/ortho.h"

#include <gdal_priv.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "core/stopwatch.h"
#include "imaging/gdal_output.h"
#include "imaging/mosaic/compose/blender.h"
#include "imaging/mosaic/compose/block_order.h"
#include "imaging/mosaic/compose/compose_block.h"
#include "imaging/mosaic/compose/exposure.h"
#include "imaging/mosaic/compose/lattice.h"
#include "imaging/mosaic/compose/seam_finder.h"
#include "imaging/mosaic/map_size.h"
#include "imaging/mosaic/outputs/overviews.h"
#include "imaging/mosaic/outputs/tiled_map_writer.h"

namespace fleetmap::imaging {
namespace {

// GDAL's block cache while the map is written, bytes.
constexpr long long kGdalCacheBytes = 256ll << 20;

// The registered photos that see the ground and their footprints.
struct Footprints {
  std::vector<int> used;
  std::vector<FootprintBox> foot;
};

// The photos that compose the map, the canvas (r->origin, size) over their
// footprints within `clip`, and the GSD (the options' or the photos'
// median).
Footprints PlaceCanvas(const BundleResult& b, const GroundSurface* ground, const MosaicOptions& o,
                       const std::optional<mission::Box>& clip, OrthoResult* r) {
  const int n = static_cast<int>(b.cameras.size());
  Footprints fp;
  fp.foot.resize(n);
  std::vector<double> gsds;
  FootprintBox all;
  double deviation_m = 0;  // the ground's farthest from the plane
  if (ground) {
    for (double z : ground->z) deviation_m = std::max(deviation_m, std::fabs(z - b.ground_z_m));
  }
  for (int c = 0; c < n; ++c) {
    if (!b.cameras[c].registered) continue;
    FootprintBox& f = fp.foot[c];
    f = FootprintOf(b, c);
    if (f.minx > f.maxx) continue;
    if (ground) WidenForRelief(b, c, deviation_m, &f);
    fp.used.push_back(c);
    const Intrinsics& in = b.intrinsics[b.cameras[c].intrinsics];
    gsds.push_back((b.cameras[c].center.z() - b.ground_z_m) / in.f);
    all.minx = std::min(all.minx, f.minx);
    all.miny = std::min(all.miny, f.miny);
    all.maxx = std::max(all.maxx, f.maxx);
    all.maxy = std::max(all.maxy, f.maxy);
  }
  if (fp.used.size() < 2) {
    throw Error(ErrorSource::kMosaic, "fewer than 2 photos were registered; nothing to mosaic", ExitCode::kStageFailed);
  }
  r->photos_used = static_cast<int>(fp.used.size());
  std::sort(gsds.begin(), gsds.end());
  r->gsd_m = o.gsd_m ? *o.gsd_m : gsds[gsds.size() / 2];
  if (clip) {
    all.minx = std::max(all.minx, clip->min.x());
    all.miny = std::max(all.miny, clip->min.y());
    all.maxx = std::min(all.maxx, clip->max.x());
    all.maxy = std::min(all.maxy, clip->max.y());
  }
  const double gsd = r->gsd_m;
  r->origin_x = std::floor(all.minx / gsd) * gsd;
  r->origin_y = std::ceil(all.maxy / gsd) * gsd;
  RequireMapWithinLimits(all.maxx - r->origin_x, r->origin_y - all.miny, gsd);
  r->width_px = static_cast<int>(std::ceil((all.maxx - r->origin_x) / gsd));
  r->height_px = static_cast<int>(std::ceil((r->origin_y - all.miny) / gsd));
  return fp;
}

// The vignetting and the exposure gains (into `r`), and each camera's
// table that removes its vignetting.
std::vector<std::vector<float>> Corrections(const PhotoSet& set, const BundleResult& b,
                                            const std::vector<PhotoPair>& pairs,
                                            const MosaicOptions& o, OrthoResult* r) {
  r->vignetting = o.vignetting_correction ? EstimateVignetting(set, b, pairs)
                                          : std::vector<Vignetting>(b.intrinsics.size());
  std::vector<std::vector<float>> devignette;
  for (const Vignetting& v : r->vignetting) devignette.push_back(InverseTable(v, kVignettingBins));
  r->gains = o.exposure_compensation
                 ? MakeGainCompensator(o.exposure_model)->Gains(GainInputs{set, b, pairs, r->vignetting})
                 : std::vector<PhotoGain>(set.photos.size());
  return devignette;
}

// Which photo draws each part of the map and what the blender adds to
// each, from the photos' views of the map's lattice (when the finder or
// the blender needs them).
SeamFields ChooseSeams(const BlockContext& ctx, const PhotoSet& set, const MosaicOptions& o,
                       SeamStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  stats->model = NameOf(o.seams, SeamModelNames());
  const std::unique_ptr<SeamFinder> finder = MakeSeamFinder(o.seams);
  const std::unique_ptr<Blender> blender = MakeBlender(o.blend);
  SeamFields fields;
  if (!finder->NeedsViews() && !blender->NeedsViews()) return fields;
  const NodeViews views = SampleNodeViews(ctx, set);
  const cv::Mat1i labels = finder->Labels(views, ctx.used, stats);
  if (!labels.empty()) ScoresFromLabels(views, labels, ctx.used, kGridStep * ctx.ortho.gsd_m, &fields);
  blender->Corrections(views, labels.empty() ? views.nadir_label : labels, ctx.used, &fields);
  stats->time_s = SecondsSince(t0);
  return fields;
}

// Blocks in an order that keeps a photo's blocks together: tiles of a
// third of a photo's footprint (so that the photos of a tile fit the
// cache), batches of at least 8 blocks for the threads.
std::vector<std::vector<BlockRect>> BlockBatches(const Footprints& fp, const OrthoResult& r,
                                                 int block_px) {
  std::vector<double> sides;
  for (int c : fp.used) {
    const FootprintBox& f = fp.foot[c];
    sides.push_back(std::min(f.maxx - f.minx, f.maxy - f.miny) / r.gsd_m);
  }
  std::nth_element(sides.begin(), sides.begin() + sides.size() / 2, sides.end());
  const int tile = std::max(1, static_cast<int>(sides[sides.size() / 2] / block_px / 3));
  return ComposeOrder(r.width_px, r.height_px, block_px, tile, std::max(8, tile * tile));
}

// Composes and writes every batch of blocks in turn: a batch's blocks in
// parallel, written in order, so that the map is the same on any number of
// threads. Sums the coverage and the seam steps into `r`.
void ComposeBatches(const BlockContext& ctx, const PhotoSet& set, PhotoCache& cache,
                    const std::vector<std::vector<BlockRect>>& batches,
                    const std::vector<std::vector<std::vector<int>>>& photos_of,
                    TiledMapWriter* writer, const ProgressFn& progress, OrthoResult* r) {
  long long inside = 0, covered = 0, blocks_done = 0, blocks_total = 0, step_count = 0;
  double step_sum = 0;
  for (const auto& batch : batches) blocks_total += static_cast<long long>(batch.size());
  for (size_t k = 0; k < batches.size(); ++k) {
    cache.Advance(static_cast<int>(k));
    std::vector<ComposedBlock> row(batches[k].size());
    std::vector<std::vector<cv::Mat>> pyramids(batches[k].size());
    cv::parallel_for_(cv::Range(0, static_cast<int>(row.size())), [&](const cv::Range& range) {
      for (int m = range.start; m < range.end; ++m) {
        row[m] = ComposeBlock(ctx, set, cache, batches[k][m], photos_of[k][m]);
        pyramids[m] = BlockPyramid(row[m].pixels, writer->overview_levels());
      }
    });
    for (size_t m = 0; m < row.size(); ++m) {
      const ComposedBlock& blk = row[m];
      inside += blk.inside;
      covered += blk.covered;
      step_sum += blk.step_sum;
      step_count += blk.step_count;
      r->seam_visibility.Add(blk.visibility);
      r->seams.insert(r->seams.end(), blk.seams.begin(), blk.seams.end());
      writer->Write(batches[k][m].x, batches[k][m].y, blk.pixels, pyramids[m]);
    }
    blocks_done += static_cast<long long>(row.size());
    if (progress) progress(blocks_done, blocks_total);
  }
  r->coverage_pct = inside > 0 ? 100.0 * covered / inside : 0.0;
  r->seam_step_dn = step_count > 0 ? step_sum / step_count : 0.0;
}

}  // namespace

OrthoResult WriteOrthomosaic(const PhotoSet& set, const BundleResult& b,
                             const GroundSurface* ground, const std::vector<PhotoPair>& pairs,
                             const MosaicOptions& o, PhotoCache& cache,
                             const std::optional<mission::Box>& clip,
                             const std::vector<mission::Polygon>& area, int epsg,
                             const std::filesystem::path& path, const ProgressFn& progress) {
  OrthoResult r;
  const Footprints fp = PlaceCanvas(b, ground, o, clip, &r);
  const std::vector<std::vector<float>> devignette = Corrections(set, b, pairs, o, &r);
  GDALAllRegister();
  const ScopedGdalCacheLimit cache_limit(kGdalCacheBytes);
  const auto t0 = std::chrono::steady_clock::now();
  TiledMapWriter writer(path, r.width_px, r.height_px, o.block_px, r.origin_x, r.origin_y,
                        r.gsd_m, epsg);
  const std::vector<float> score_offset = ScoreOffsets(b, fp.used);
  BlockContext ctx{b, r, devignette, fp.used, fp.foot, area, o.feather_m, ground, score_offset};
  const SeamFields seams = ChooseSeams(ctx, set, o, &r.seam_finder);
  ctx.seams = &seams;
  const std::vector<std::vector<BlockRect>> batches = BlockBatches(fp, r, o.block_px);
  std::vector<std::vector<std::vector<int>>> photos_of;
  std::vector<std::vector<int>> steps = ComposeSchedule(ctx, set, batches, &photos_of);
  for (int c : fp.used) {
    if (steps[c].empty()) r.photos_hidden.push_back(c);
  }
  r.photos_used = static_cast<int>(fp.used.size() - r.photos_hidden.size());
  cache.Schedule(std::move(steps));
  ComposeBatches(ctx, set, cache, batches, photos_of, &writer, progress, &r);
  cache.ClearSchedule();
  writer.Flush();
  r.compose_time_s = SecondsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  writer.ConvertToCog(NameOf(o.compress, CompressionNames()));
  r.cog_time_s = SecondsSince(t1);
  return r;
}

}  // namespace fleetmap::imaging
