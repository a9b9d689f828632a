#pragma once
#include <filesystem>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>

#include "imaging/check/photo_footprint.h"
#include "mission/polygon.h"

namespace fleetmap::imaging {

/// A quick map: each photo's reduced decode laid on the ground through its
/// footprint, the photo whose nadir is nearest winning each pixel (so the
/// order the photos are painted in does not matter). Paint() may be called
/// from several threads.
class PreviewMap {
 public:
  /// North-up over `box` (the set's UTM metres) at `gsd_m` per pixel.
  PreviewMap(const mission::Box& box, double gsd_m);

  void Paint(const cv::Mat& bgr, const GroundFootprint& footprint, const Eigen::Vector2d& nadir,
             int photo);
  /// A Cloud Optimized GeoTIFF, RGB with an alpha band, in the frame `wkt`.
  void WriteCog(const std::filesystem::path& path, const std::string& wkt) const;
  const cv::Mat& image() const { return image_; }  ///< BGR, black where no photo
  const cv::Mat& painted() const { return painted_; }  ///< 255 where a photo is
  double gsd_m() const { return gsd_m_; }
  const mission::Box& box() const { return box_; }

 private:
  mission::Box box_;
  double gsd_m_;
  cv::Mat image_, painted_, distance_, owner_;
  std::mutex mutex_;
};

}  // namespace fleetmap::imaging
