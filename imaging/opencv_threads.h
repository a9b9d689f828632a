#pragma once

namespace fleetmap::imaging {

/// OpenCV's thread count set while it lives and restored after, so that a
/// stage's `threads` option does not carry over into the next stage (the
/// capture's into the mosaic). 0 leaves the count as it is.
class ScopedOpenCvThreads {
 public:
  explicit ScopedOpenCvThreads(int threads);
  ~ScopedOpenCvThreads();
  ScopedOpenCvThreads(const ScopedOpenCvThreads&) = delete;
  ScopedOpenCvThreads& operator=(const ScopedOpenCvThreads&) = delete;

 private:
  int old_;
  bool set_;
};

}  // namespace fleetmap::imaging
