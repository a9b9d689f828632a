#include "imaging/mosaic/mosaic.h"
#include "imaging/mosaic/map_size.h"

#include <chrono>
#include <cmath>

#include "imaging/mosaic/features/matching.h"
#include "core/process_memory.h"
#include "core/stopwatch.h"
#include "core/text_format.h"

namespace fleetmap::imaging {
namespace {

constexpr int kFullPyramidLevels = 8;  // ORB's default: 1 to 3.6

}  // namespace

// The largest ratio of heights above the ground between the two photos of
// a candidate pair that the block left in different groups: how far apart
// in scale are the groups that more pyramid levels might tie together.
// Only registered photos have a height the images measured; a lone photo's
// is its geotag's guess (Seneca's IMG_0579 started at 51 m among
// neighbours at 64 to 70 m).
double WidestScaleRatio(const BundleResult& b, const std::vector<std::pair<int, int>>& candidates) {
  double widest = 1.0;
  for (const auto& [i, j] : candidates) {
    const CameraEstimate& a = b.cameras[i];
    const CameraEstimate& c = b.cameras[j];
    if (!a.registered || !c.registered || b.component[i] == b.component[j]) continue;
    const double ha = a.center.z() - b.ground_z_m, hc = c.center.z() - b.ground_z_m;
    if (!(ha > 0 && hc > 0)) continue;
    widest = std::max(widest, std::max(ha, hc) / std::min(ha, hc));
  }
  return widest;
}

// The seam tie points, placed over the surface the features' tie points
// give, and the block adjusted once more with them (AdjustOverTiePoints):
// the features leave the seams' ground to the poses' and the lens model's
// extrapolation, and a seam shows what they miss there (Seneca: seams
// 1.12 px RMS without, 0.95 with; a second round of ties at the adjusted
// poses changed nothing).
SeamTies TieTheSeams(const PhotoSet& set, const MosaicOptions& o, BundleResult* b) {
  const SurfaceFit first = FitGroundSurface(*b, GroundChoice::kSurface);
  SeamTies ties = AddSeamTiePoints(set, first.surface.empty() ? nullptr : &first.surface, o, b);
  if (ties.added > 0) {
    const auto start = std::chrono::steady_clock::now();
    ties.adjusted_rms_px = AdjustOverTiePoints(set, o, b);
    ties.adjust_s = SecondsSince(start);
  }
  return ties;
}

namespace {

// The photos' features, their pairs and the bundle adjustment of one try.
struct Block {
  std::vector<PhotoFeatures> features;
  std::vector<PhotoPair> pairs;
  BundleResult bundle;
};

// Features, pairs and the bundle adjustment with the options `with`.
Block Adjust(const MosaicInputs& in, const std::vector<std::pair<int, int>>& candidates,
             const MosaicOptions& with, const ProgressFn& matching, MosaicReport* r) {
  Block k;
  auto t = std::chrono::steady_clock::now();
  k.features = DetectFeatures(r->photos, with);
  for (const PhotoFeatures& p : k.features) r->timing.feature_decode_s += p.decode_time_s;
  r->timing.features_s += SecondsSince(t);
  r->timing.features_peak_mb = PeakMemoryMb();
  t = std::chrono::steady_clock::now();
  k.pairs = MatchPairs(k.features, candidates, with, matching);
  r->timing.matching_s += SecondsSince(t);
  r->timing.matching_peak_mb = PeakMemoryMb();
  // The descriptors serve only to match: freed before the adjustment
  // (6 000 features of 32 bytes a photo are 1.9 GB at 10 000 photos).
  for (PhotoFeatures& f : k.features) {
    f.descriptors.release();
    f.anchor_descriptors.release();
  }
  ReleaseFreedMemory();
  t = std::chrono::steady_clock::now();
  k.bundle = AdjustBundle(r->photos, k.features, k.pairs, with, in.survey_photos_only);
  r->timing.bundle_s += SecondsSince(t);
  r->timing.bundle_peak_mb = PeakMemoryMb();
  return k;
}

// Photos from different heights (a fleet in altitude layers) can differ
// in scale by more than the short pyramid spans: when the block comes out
// in pieces (more than one photo outside the largest: a lone photo over
// water is no reason) and its pairs' photos differ in scale by more than
// those levels span, again on the full pyramid, kept if that ties more
// together.
Block AdjustOnTheFullPyramidIfNeeded(const MosaicInputs& in,
                                     const std::vector<std::pair<int, int>>& candidates,
                                     const MosaicOptions& o, const ProgressFn& matching,
                                     Block block, MosaicReport* r) {
  r->pyramid_levels = o.pyramid_levels;
  const int outside = static_cast<int>(r->photos.photos.size()) - block.bundle.largest_component;
  const double widest = WidestScaleRatio(block.bundle, candidates);
  const std::string levels = std::to_string(o.pyramid_levels) + " levels";
  if (o.features != FeatureDetector::kOrb || o.pyramid_levels >= kFullPyramidLevels) {
    r->pyramid_reason = "as set";
  } else if (outside <= 1) {
    r->pyramid_reason = "the block held together on " + levels;
  } else if (widest <= kShortPyramidSpan) {
    r->pyramid_reason = "the photos of the groups' unmatched pairs differ in scale by at most " +
                        Fixed(widest, 2) + " x, which " + levels + " span: more would tie no more";
  } else {
    MosaicOptions full = o;
    full.pyramid_levels = kFullPyramidLevels;
    Block wide = Adjust(in, candidates, full, matching, r);
    const bool better = wide.bundle.components < block.bundle.components ||
                        (wide.bundle.components == block.bundle.components &&
                         wide.bundle.largest_component > block.bundle.largest_component);
    r->pyramid_reason = "the block came apart on " + levels + ", the photos of the groups' " +
                        "unmatched pairs up to " + Fixed(widest, 2) + " x apart in scale; " +
                        std::to_string(kFullPyramidLevels) + " levels " +
                        (better ? "tied more together" : "tied no more, so not kept");
    if (better) {
      r->pyramid_levels = kFullPyramidLevels;
      return wide;
    }
  }
  return block;
}

// ORB's strongest responses cluster on texture that does not repeat
// between views (sand, grass and paths under a DJI): when its block holds
// less than kSecondDetectorShare of the photos, every pair is matched
// again with AKAZE, kept if that ties more together. On Brighton Beach
// (18 DJI photos) ORB tied 10 and AKAZE 18; Seneca's ORB block holds 96 %
// and never pays AKAZE's time (3 s a photo against ORB's 0.04).
constexpr double kSecondDetectorShare = 0.9;

Block AdjustWithASecondDetectorIfNeeded(const MosaicInputs& in,
                                        const std::vector<std::pair<int, int>>& candidates,
                                        const MosaicOptions& o, const ProgressFn& matching,
                                        Block block, MosaicReport* r) {
  const int photos = static_cast<int>(r->photos.photos.size());
  const int held = block.bundle.largest_component;
  if (o.features != FeatureDetector::kOrb || held >= kSecondDetectorShare * photos) {
    r->detector_reason = o.features != FeatureDetector::kOrb ? "as set" : "the block held " +
        std::to_string(held) + " of " + std::to_string(photos) + " photos with " + r->features;
    return block;
  }
  MosaicOptions second = o;
  second.features = FeatureDetector::kAkaze;
  Block other = Adjust(in, candidates, second, matching, r);
  const bool better = other.bundle.largest_component > held;
  r->detector_reason = "the block held " + std::to_string(held) + " of " + std::to_string(photos) +
                       " photos with orb; akaze " + std::to_string(other.bundle.largest_component) +
                       (better ? ", so akaze's were kept" : ", not kept");
  if (!better) return block;
  r->features = NameOf(second.features, FeatureDetectorNames());
  return other;
}

// The ground's shape from the tie points (with the seams' when asked),
// written as map/dsm.tif.
void FitTheGround(const MosaicOptions& o, const std::filesystem::path& map_path,
                  MosaicReport* r) {
  const auto t = std::chrono::steady_clock::now();
  if (o.seam_tie_step_m > 0) {
    r->seam_ties = TieTheSeams(r->photos, o, &r->bundle);
    r->timing.seam_ties_s = r->seam_ties.time_s + r->seam_ties.adjust_s;
  }
  r->ground = FitGroundSurface(r->bundle, o.ground);
  if (!r->ground.surface.empty()) {
    WriteGroundSurface(r->ground.surface, r->photos.frame.epsg(),
                       NameOf(o.compress, CompressionNames()), map_path.parent_path() / "dsm.tif");
  }
  r->timing.ground_s = SecondsSince(t);
  r->timing.ground_peak_mb = PeakMemoryMb();
}

// With the ground sampling distance set, the map is at least as large as
// the geotags' extent: checked before the minutes of matching, not when
// the raster is made.
void RequireMapOfGeotagsWithinLimits(const PhotoSet& set, const MosaicOptions& o) {
  if (!o.gsd_m) return;
  Eigen::Vector2d lo = set.photos.front().gps.head<2>(), hi = lo;
  for (const Photo& p : set.photos) {
    lo = lo.cwiseMin(p.gps.head<2>());
    hi = hi.cwiseMax(p.gps.head<2>());
  }
  RequireMapWithinLimits(hi.x() - lo.x(), hi.y() - lo.y(), *o.gsd_m);
}

// Every photo that is not in the map, and why: skipped when read, left out
// of the block, hidden by nearer photos, or undecodable at full size.
void ListPhotosNotInMap(const PhotoCache& cache, MosaicReport* r) {
  r->not_in_map = r->photos.skipped;
  r->not_in_map.insert(r->not_in_map.end(), r->bundle.not_mapped.begin(),
                       r->bundle.not_mapped.end());
  for (int i : r->ortho.photos_hidden) {
    const bool apart = r->bundle.component[i] != r->bundle.largest_group;
    r->not_in_map.push_back({r->photos.photos[i].name,
                             apart ? "matches none of the main block, whose photos see all of its "
                                     "ground"
                                   : "other photos draw all of its ground (nearer its nadir, or "
                                     "seamed where the views agree)"});
  }
  for (int i : cache.undecodable()) {
    const std::string why = "cannot be decoded at full size";
    r->not_in_map.push_back({r->photos.photos[i].name, why});
    r->warnings.push_back(r->photos.photos[i].name + ": " + why +
                          "; the map has none of its pixels");
  }
}

// The map's accuracy against the markers and across the seams.
void MeasureTheMap(const MosaicInputs& in, const MosaicOptions& o,
                   const std::filesystem::path& map_path, MosaicReport* r) {
  const auto t = std::chrono::steady_clock::now();
  const std::vector<KnownMarker> markers = ReadMarkers(in.markers_file);
  r->has_markers = !markers.empty();
  const double search = 3.0 * o.gps_sigma_m + 2.0;
  r->quality = MeasureQuality(map_path, r->ortho, r->bundle.component, markers, search);
  r->expected_gps_only_m =
      o.gps_sigma_m / std::sqrt(std::max<size_t>(1, r->photos.photos.size()));
  r->timing.quality_s = SecondsSince(t);
}

}  // namespace

MosaicReport BuildMosaic(const MosaicInputs& in, const MosaicOptions& o,
                         const std::filesystem::path& map_path, const ProgressFn& matching,
                         const ProgressFn& composing) {
  RequireValid(o, ErrorSource::kMosaic);
  MosaicReport r;
  r.features = NameOf(o.features, FeatureDetectorNames());
  const auto start = std::chrono::steady_clock::now();
  r.photos = LoadPhotoSet(in.images, in.camera, o.sensor_width_mm, in.gcp_file, in.geo_file);
  RequireMapOfGeotagsWithinLimits(r.photos, o);
  r.warnings = r.photos.warnings;
  r.photos_input = static_cast<int>(r.photos.photos.size() + r.photos.skipped.size());
  r.timing.load_s = SecondsSince(start);

  const auto candidates = CandidatePairs(r.photos, o);
  r.pairs_candidate = static_cast<int>(candidates.size());
  Block block = AdjustOnTheFullPyramidIfNeeded(in, candidates, o, matching,
                                               Adjust(in, candidates, o, matching, &r), &r);
  block = AdjustWithASecondDetectorIfNeeded(in, candidates, o, matching, std::move(block), &r);
  r.bundle = std::move(block.bundle);
  for (const std::string& w : r.bundle.warnings) r.warnings.push_back(w);
  FitTheGround(o, map_path, &r);

  PhotoCache cache(r.photos, o.cache_mb);
  r.ortho = WriteOrthomosaic(r.photos, r.bundle, r.ground.used ? &r.ground.surface : nullptr,
                             block.pairs, o, cache, in.clip, in.area, r.photos.frame.epsg(),
                             map_path, composing);
  ListPhotosNotInMap(cache, &r);
  RequireUnchangedSince(r.photos, in.images);
  r.timing.compose_s = r.ortho.compose_time_s;
  r.timing.map_peak_mb = PeakMemoryMb();
  r.timing.cog_s = r.ortho.cog_time_s;
  r.vegetation = WriteVegetationIndex(map_path, o.band_order, o.vegetation_gsd_m,
                                      NameOf(o.compress, CompressionNames()), o.block_px,
                                      map_path.parent_path() / "vegetation.tif");
  r.timing.vegetation_s = r.vegetation.time_s;
  MeasureTheMap(in, o, map_path, &r);
  r.timing.photo_decode_s = cache.decode_time_s();
  r.timing.photo_decodes = cache.decodes();
  r.timing.peak_cache_bytes = cache.peak_bytes();
  r.timing.total_s = SecondsSince(start);
  return r;
}

}  // namespace fleetmap::imaging
