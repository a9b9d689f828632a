#include "imaging/mosaic/map_size.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/text_format.h"

namespace fleetmap::imaging {

void RequireMapWithinLimits(double width_m, double height_m, double gsd_m) {
  const double w_px = std::ceil(width_m / gsd_m), h_px = std::ceil(height_m / gsd_m);
  if (w_px * h_px <= kMaxMapPixels && std::max(w_px, h_px) <= kMaxMapSidePx) return;
  const double finest_m = std::max(std::sqrt(width_m * height_m / kMaxMapPixels),
                                   std::max(width_m, height_m) / kMaxMapSidePx);
  throw Error(ErrorSource::kMosaic,
              "the map would be " + Fixed(w_px, 0) + " x " + Fixed(h_px, 0) + " px (" +
                  Fixed(w_px * h_px / 1e9, 1) + " gigapixels) for " + Fixed(width_m, 0) + " x " +
                  Fixed(height_m, 0) + " m at " + Fixed(gsd_m * 100, 2) +
                  " cm a pixel, more than the " + Fixed(kMaxMapPixels / 1e9, 0) +
                  " gigapixels and " + Fixed(kMaxMapSidePx, 0) +
                  " px a side fleetmap makes: set mosaic.gsd_m (--gsd-m) to at least " +
                  Fixed(finest_m * 1.001, 4) + " m",
              ExitCode::kBadInput);
}

}  // namespace fleetmap::imaging
