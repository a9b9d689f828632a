#include "imaging/opencv_threads.h"

#include <opencv2/core.hpp>

namespace fleetmap::imaging {

ScopedOpenCvThreads::ScopedOpenCvThreads(int threads)
    : old_(cv::getNumThreads()), set_(threads > 0) {
  if (set_) cv::setNumThreads(threads);
}

ScopedOpenCvThreads::~ScopedOpenCvThreads() {
  if (set_) cv::setNumThreads(old_);
}

}  // namespace fleetmap::imaging
