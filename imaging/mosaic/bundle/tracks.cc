#include "imaging/mosaic/bundle/tracks.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/union_find.h"
#include "imaging/mosaic/grid_cell.h"

namespace fleetmap::imaging::bundle {
namespace {

constexpr int kMaxMatchesPerPair = 100;
// Matches the bundle takes in all: past kMatchBudget / kMaxMatchesPerPair
// pairs (15 000: about 3 000 photos) each pair gives fewer, down to
// kMinMatchesPerPair, so that memory stays under 4 GB at 10 000 photos
// (3.7 million observations took 4.7 GB in the solver).
constexpr long kMatchBudget = 1'500'000;
constexpr int kMinMatchesPerPair = 30;
int MatchesPerPair(size_t pairs) {
  if (pairs == 0) return kMaxMatchesPerPair;
  const long share = kMatchBudget / static_cast<long>(pairs);
  return static_cast<int>(std::clamp<long>(share, kMinMatchesPerPair, kMaxMatchesPerPair));
}

// Up to `count` of a pair's matches, spread over the first photo: taken in
// turn from the cells of an 8 x 6 grid (so that the corners, where the lens
// distortion shows, keep theirs), in match order within a cell.
std::vector<size_t> SpreadMatches(const PhotoPair& pr, const PhotoFeatures& fa, int width,
                                  int height, int count) {
  std::vector<size_t> out;
  if (static_cast<int>(pr.matches.size()) <= count) {
    for (size_t k = 0; k < pr.matches.size(); ++k) out.push_back(k);
    return out;
  }
  constexpr int kCols = 8, kRows = 6;
  std::vector<std::vector<size_t>> cells(kCols * kRows);
  for (size_t k = 0; k < pr.matches.size(); ++k) {
    cells[GridCell(fa.points[pr.matches[k].first], width, height, kCols, kRows)].push_back(k);
  }
  for (size_t round = 0; static_cast<int>(out.size()) < count; ++round) {
    bool any = false;
    for (const std::vector<size_t>& c : cells) {
      if (round < c.size() && static_cast<int>(out.size()) < count) {
        out.push_back(c[round]);
        any = true;
      }
    }
    if (!any) break;
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// Tracks: features linked by matches across photos, each seen at most once
// per photo, its ground point started from the mean back-projection.
std::vector<Track> BuildTracks(const std::vector<PhotoPair>& pairs,
                               const std::vector<PhotoFeatures>& features, const BundleResult& b,
                               int n) {
  std::vector<int> offset(n + 1, 0);
  for (int i = 0; i < n; ++i) offset[i + 1] = offset[i] + static_cast<int>(features[i].points.size());
  UnionFind uf(offset[n]);
  std::vector<std::vector<size_t>> chosen(pairs.size());
  const int per_pair = MatchesPerPair(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    const Intrinsics& in = b.intrinsics[b.cameras[pairs[p].a].intrinsics];
    chosen[p] = SpreadMatches(pairs[p], features[pairs[p].a], in.width, in.height, per_pair);
  }
  auto each_match = [&](auto&& fn) {
    for (size_t p = 0; p < pairs.size(); ++p) {
      for (size_t k : chosen[p]) fn(pairs[p], pairs[p].matches[k]);
    }
  };
  each_match([&](const PhotoPair& pr, std::pair<int, int> m) {
    uf.Join(offset[pr.a] + m.first, offset[pr.b] + m.second);
  });
  std::map<int, std::vector<std::pair<int, int>>> track_obs;
  std::vector<char> used(offset[n], 0);
  each_match([&](const PhotoPair& pr, std::pair<int, int> m) {
    for (auto [photo, idx] : {std::pair{pr.a, m.first}, {pr.b, m.second}}) {
      const int key = offset[photo] + idx;
      if (used[key]) continue;
      used[key] = 1;
      track_obs[uf.Find(key)].push_back({photo, idx});
    }
  });
  std::vector<Track> tracks;
  for (auto& [root, obs] : track_obs) {
    if (obs.size() < 2) continue;
    std::vector<int> photos;
    for (auto [p, i] : obs) photos.push_back(p);
    std::sort(photos.begin(), photos.end());
    if (std::adjacent_find(photos.begin(), photos.end()) != photos.end()) continue;
    Track t;
    t.obs = obs;
    double sx = 0, sy = 0;
    int cnt = 0;
    for (auto [p, i] : obs) {
      const cv::Point2f pt = features[p].points[i];
      const Eigen::Vector2d g = BackProject(b, p, pt.x, pt.y);
      if (!std::isfinite(g.x())) continue;
      sx += g.x();
      sy += g.y();
      ++cnt;
    }
    if (cnt == 0) continue;
    t.xyz[0] = sx / cnt;
    t.xyz[1] = sy / cnt;
    t.xyz[2] = 0.0;
    tracks.push_back(std::move(t));
  }
  return tracks;
}

// Step 7: the tracks as tie points, for the ground surface: their
// observations by registered photos, two or more.
void KeepTiePoints(const std::vector<PhotoFeatures>& features, const std::vector<Track>& tracks,
                   BundleResult* b) {
  for (const Track& t : tracks) {
    TiePoint tp;
    tp.xy = Eigen::Vector2d(t.xyz[0], t.xyz[1]);
    tp.z_m = b->ground_z_m + t.xyz[2];  // 0 on the plane
    for (auto [p, i] : t.obs) {
      if (!b->cameras[p].registered) continue;
      const cv::Point2f pt = features[p].points[i];
      tp.seen.emplace_back(p, Eigen::Vector2d(pt.x, pt.y));
    }
    if (tp.seen.size() >= 2) b->tie_points.push_back(std::move(tp));
  }
}

}  // namespace fleetmap::imaging::bundle
