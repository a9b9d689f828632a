#include "imaging/gdal_output.h"

#include <algorithm>
#include <gdal.h>

#include "mission/error.h"
#include "mission/output_files.h"

namespace fleetmap::imaging {

void FailRaster(const std::filesystem::path& path, const std::string& what) {
  const char* gdal = CPLGetLastErrorMsg();
  throw Error("imaging",
              path.string() + ": " + what + (gdal && *gdal ? ": " + std::string(gdal) : "") +
                  DiskFullHint(path),
              3);
}

ScopedGdalCacheLimit::ScopedGdalCacheLimit(long long max_bytes) : old_(GDALGetCacheMax64()) {
  GDALSetCacheMax64(std::min<GIntBig>(old_, max_bytes));
}

ScopedGdalCacheLimit::~ScopedGdalCacheLimit() { GDALSetCacheMax64(old_); }

}  // namespace fleetmap::imaging
