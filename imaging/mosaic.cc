#include "imaging/mosaic.h"

#include <chrono>
#include <cmath>

#include "imaging/matching.h"
#include "mission/stopwatch.h"

namespace fleetmap::imaging {
namespace {

constexpr int kFullPyramidLevels = 8;  // ORB's default: 1 to 3.6

}  // namespace

MosaicReport BuildMosaic(const MosaicInputs& in, const MosaicOptions& o,
                         const std::filesystem::path& map_path, const ProgressFn& matching,
                         const ProgressFn& composing) {
  MosaicReport r;
  r.features = o.features;
  const auto start = std::chrono::steady_clock::now();
  auto t = start;
  r.photos = LoadPhotoSet(in.images, in.camera, o.sensor_width_mm, in.gcp_file);
  r.warnings = r.photos.warnings;
  r.photos_input = static_cast<int>(r.photos.photos.size() + r.photos.skipped.size());
  r.timing.load_s = SecondsSince(t);

  const auto candidates = CandidatePairs(r.photos, o);
  r.pairs_candidate = static_cast<int>(candidates.size());
  // Features, pairs and the bundle adjustment with the given options.
  struct Block {
    std::vector<PhotoFeatures> features;
    std::vector<PhotoPair> pairs;
    BundleResult bundle;
  };
  auto adjust = [&](const MosaicOptions& with) {
    Block k;
    t = std::chrono::steady_clock::now();
    k.features = DetectFeatures(r.photos, with);
    for (const PhotoFeatures& p : k.features) r.timing.feature_decode_s += p.decode_time_s;
    r.timing.features_s += SecondsSince(t);
    t = std::chrono::steady_clock::now();
    k.pairs = MatchPairs(k.features, candidates, with, matching);
    r.timing.matching_s += SecondsSince(t);
    t = std::chrono::steady_clock::now();
    k.bundle = AdjustBundle(r.photos, k.features, k.pairs, with, in.survey_photos_only);
    r.timing.bundle_s += SecondsSince(t);
    return k;
  };
  Block block = adjust(o);
  r.pyramid_levels = o.pyramid_levels;
  // Photos from different heights (a fleet in altitude layers) can differ
  // in scale by more than the short pyramid spans: when the block comes out
  // in pieces (more than one photo outside the largest: a lone photo over
  // water is no reason), again on the full pyramid, kept if that ties more
  // together.
  const int outside =
      static_cast<int>(r.photos.photos.size()) - block.bundle.largest_component;
  if (o.features == "orb" && o.pyramid_levels < kFullPyramidLevels && outside > 1) {
    MosaicOptions full = o;
    full.pyramid_levels = kFullPyramidLevels;
    Block wide = adjust(full);
    if (wide.bundle.components < block.bundle.components ||
        (wide.bundle.components == block.bundle.components &&
         wide.bundle.largest_component > block.bundle.largest_component)) {
      block = std::move(wide);
      r.pyramid_levels = kFullPyramidLevels;
    }
  }
  r.bundle = std::move(block.bundle);
  for (const std::string& w : r.bundle.warnings) r.warnings.push_back(w);
  const std::vector<PhotoPair>& pairs = block.pairs;

  PhotoCache cache(r.photos, o.cache_mb);
  r.ortho = WriteOrthomosaic(r.photos, r.bundle, pairs, o, cache, in.clip, in.area,
                             r.photos.frame.epsg(), map_path, composing);
  r.not_in_map = r.photos.skipped;
  r.not_in_map.insert(r.not_in_map.end(), r.bundle.not_mapped.begin(), r.bundle.not_mapped.end());
  for (int i : cache.undecodable()) {
    const std::string why = "cannot be decoded at full size";
    r.not_in_map.push_back({r.photos.photos[i].name, why});
    r.warnings.push_back(r.photos.photos[i].name + ": " + why + "; the map has none of its pixels");
  }
  r.timing.compose_s = r.ortho.compose_time_s;
  r.timing.cog_s = r.ortho.cog_time_s;

  BandOrder order = BandOrder::kRgb;
  ParseBandOrder(o.band_order, &order);  // checked where the options are read
  r.vegetation = WriteVegetationIndex(map_path, order, o.vegetation_gsd_m, o.compress, o.block_px,
                                      map_path.parent_path() / "vegetation.tif");
  r.timing.vegetation_s = r.vegetation.time_s;

  t = std::chrono::steady_clock::now();
  const std::vector<KnownMarker> markers = ReadMarkers(in.markers_file);
  r.has_markers = !markers.empty();
  const double search = 3.0 * o.gps_sigma_m + 2.0;
  r.quality = MeasureQuality(map_path, r.ortho, markers, search);
  r.expected_gps_only_m = o.gps_sigma_m / std::sqrt(std::max<size_t>(1, r.photos.photos.size()));
  r.timing.quality_s = SecondsSince(t);
  r.timing.photo_decode_s = cache.decode_time_s();
  r.timing.photo_decodes = cache.decodes();
  r.timing.peak_cache_bytes = cache.peak_bytes();
  r.timing.total_s = SecondsSince(start);
  return r;
}

}  // namespace fleetmap::imaging
