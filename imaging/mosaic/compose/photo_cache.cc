#include "imaging/mosaic/compose/photo_cache.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "core/stopwatch.h"
#include "imaging/mosaic/features/matching.h"

namespace fleetmap::imaging {

PhotoCache::PhotoCache(const PhotoSet& set, double budget_mb, int gray_width_px)
    : set_(set),
      gray_width_px_(gray_width_px),
      budget_(static_cast<long long>(budget_mb * 1048576.0)),
      images_(set.photos.size()),
      last_use_(set.photos.size(), 0),
      undecodable_(set.photos.size(), false) {}

std::vector<int> PhotoCache::undecodable() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<int> out;
  for (size_t i = 0; i < undecodable_.size(); ++i) {
    if (undecodable_[i]) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::shared_ptr<const cv::Mat> PhotoCache::Get(int photo) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_use_[photo] = ++clock_;
    if (images_[photo]) return images_[photo];
  }
  // Decode outside the lock so that two threads decode two photos at once.
  const auto t0 = std::chrono::steady_clock::now();
  const Photo& p = set_.photos[photo];
  const int flags =
      gray_width_px_ > 0 ? ReducedGrayFlag(p.width_px, gray_width_px_) : cv::IMREAD_COLOR;
  auto image = std::make_shared<const cv::Mat>(DecodeImage(p.path, flags));
  const double took = SecondsSince(t0);
  std::lock_guard<std::mutex> lock(mutex_);
  if (images_[photo]) return images_[photo];  // another thread was faster
  decode_time_s_ += took;
  ++decodes_;
  if (image->empty()) undecodable_[photo] = true;
  images_[photo] = image;
  bytes_ += static_cast<long long>(image->total() * image->elemSize());
  while (bytes_ > budget_) {
    int victim = -1;
    for (size_t i = 0; i < images_.size(); ++i) {
      if (static_cast<int>(i) == photo || !images_[i]) continue;
      if (victim < 0 || NextUse(i) > NextUse(victim) ||
          (NextUse(i) == NextUse(victim) && last_use_[i] < last_use_[victim])) {
        victim = static_cast<int>(i);
      }
    }
    if (victim < 0) break;
    Drop(victim);
  }
  peak_bytes_ = std::max(peak_bytes_, bytes_);
  return image;
}

void PhotoCache::Drop(int photo) {
  bytes_ -= static_cast<long long>(images_[photo]->total() * images_[photo]->elemSize());
  images_[photo].reset();
}

// The step at which a photo is next needed (the later, the sooner it goes);
// 0 for all without a schedule (least recently used decides).
int PhotoCache::NextUse(size_t photo) const {
  if (steps_.empty()) return 0;
  const std::vector<int>& s = steps_[photo];
  const auto it = std::lower_bound(s.begin(), s.end(), step_);
  return it == s.end() ? std::numeric_limits<int>::max() : *it;
}

void PhotoCache::Schedule(std::vector<std::vector<int>> steps) {
  std::lock_guard<std::mutex> lock(mutex_);
  steps_ = std::move(steps);
  steps_.resize(images_.size());
  step_ = 0;
}

void PhotoCache::Advance(int step) {
  std::lock_guard<std::mutex> lock(mutex_);
  step_ = step;
  for (size_t i = 0; i < images_.size() && !steps_.empty(); ++i) {
    if (images_[i] && NextUse(i) == std::numeric_limits<int>::max()) Drop(static_cast<int>(i));
  }
}

void PhotoCache::ClearSchedule() {
  std::lock_guard<std::mutex> lock(mutex_);
  steps_.clear();
}

}  // namespace fleetmap::imaging
