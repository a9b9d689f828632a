#include "imaging/mosaic.h"

#include <chrono>
#include <cmath>

#include "imaging/matching.h"
#include "mission/stopwatch.h"

namespace fleetmap::imaging {

MosaicReport BuildMosaic(const MosaicInputs& in, const MosaicOptions& o,
                         const std::filesystem::path& map_path, const ProgressFn& matching,
                         const ProgressFn& composing) {
  MosaicReport r;
  r.features = o.features;
  const auto start = std::chrono::steady_clock::now();
  auto t = start;
  r.photos = LoadPhotoSet(in.images, in.camera, in.gcp_file);
  r.warnings = r.photos.warnings;
  r.photos_input = static_cast<int>(r.photos.photos.size() + r.photos.warnings.size());
  r.timing.load_s = SecondsSince(t);

  t = std::chrono::steady_clock::now();
  const std::vector<PhotoFeatures> features = DetectFeatures(r.photos, o);
  for (const PhotoFeatures& f : features) r.timing.feature_decode_s += f.decode_time_s;
  r.timing.features_s = SecondsSince(t);

  t = std::chrono::steady_clock::now();
  const auto candidates = CandidatePairs(r.photos, o);
  r.pairs_candidate = static_cast<int>(candidates.size());
  std::vector<PhotoPair> pairs = MatchPairs(features, candidates, o, matching);
  r.timing.matching_s = SecondsSince(t);

  t = std::chrono::steady_clock::now();
  r.bundle = AdjustBundle(r.photos, features, pairs, o);
  for (const std::string& w : r.bundle.warnings) r.warnings.push_back(w);
  r.timing.bundle_s = SecondsSince(t);

  PhotoCache cache(r.photos, o.cache_mb);
  r.ortho = WriteOrthomosaic(r.photos, r.bundle, pairs, o, cache, in.clip, in.area,
                             r.photos.frame.epsg(), map_path, composing);
  r.timing.compose_s = r.ortho.compose_time_s;
  r.timing.cog_s = r.ortho.cog_time_s;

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
