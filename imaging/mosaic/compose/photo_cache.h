#pragma once
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <vector>

#include "imaging/mosaic/photo_set.h"

namespace fleetmap::imaging {

/// Decoded photos, kept up to a memory budget (least recently used first
/// out): full size in colour, or with `gray_width_px`, in grayscale reduced
/// by the JPEG decoder to at most that width (ReducedGrayFlag).
/// Thread-safe; a photo in use stays alive after eviction.
class PhotoCache {
 public:
  PhotoCache(const PhotoSet& set, double budget_mb, int gray_width_px = 0);
  /// The photo, decoded on first use; an empty image when it cannot be
  /// decoded (the map then leaves its ground to the other photos).
  std::shared_ptr<const cv::Mat> Get(int photo);
  /// The photos Get could not decode, ascending.
  std::vector<int> undecodable() const;
  /// Tells the cache in which steps each photo is needed (`steps[i]`,
  /// ascending; empty: never). From then on, Advance(step) drops the photos
  /// that no later step needs, and a full cache drops the photo needed
  /// latest (Belady's rule) instead of the least recently used.
  void Schedule(std::vector<std::vector<int>> steps);
  void Advance(int step);
  /// Back to least recently used.
  void ClearSchedule();
  double decode_time_s() const { return decode_time_s_; }
  int decodes() const { return decodes_; }
  long long peak_bytes() const { return peak_bytes_; }

 private:
  const PhotoSet& set_;
  int gray_width_px_;
  long long budget_, bytes_ = 0, peak_bytes_ = 0;
  std::vector<std::shared_ptr<const cv::Mat>> images_;
  std::vector<long long> last_use_;
  long long clock_ = 0;
  std::vector<std::vector<int>> steps_;  // empty: no schedule
  int NextUse(size_t photo) const;
  int step_ = 0;
  void Drop(int photo);
  double decode_time_s_ = 0.0;
  int decodes_ = 0;
  std::vector<bool> undecodable_;
  mutable std::mutex mutex_;
};

}  // namespace fleetmap::imaging
