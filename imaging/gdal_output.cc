#include "imaging/gdal_output.h"

#include <algorithm>
#include <gdal.h>

#include "core/error.h"
#include "core/output_files.h"

namespace fleetmap::imaging {

void FailRaster(const std::filesystem::path& path, const std::string& what) {
  const char* gdal = CPLGetLastErrorMsg();
  throw Error(ErrorSource::kIo,
              path.string() + ": " + what + (gdal && *gdal ? ": " + std::string(gdal) : "") +
                  DiskFullHint(path),
              ExitCode::kIo);
}

CPLStringList TiledOptions(int block_px) {
  CPLStringList options;
  options.SetNameValue("TILED", "YES");
  options.SetNameValue("BLOCKXSIZE", std::to_string(block_px).c_str());
  options.SetNameValue("BLOCKYSIZE", std::to_string(block_px).c_str());
  options.SetNameValue("BIGTIFF", "IF_SAFER");
  return options;
}

CPLStringList CogOptions(const std::string& compress, int block_px, bool floating_point) {
  CPLStringList copt;
  copt.SetNameValue("COMPRESS", compress.c_str());
  if (compress != "NONE") copt.SetNameValue("PREDICTOR", floating_point ? "3" : "YES");
  if (compress == "DEFLATE" || compress == "ZSTD") copt.SetNameValue("LEVEL", "1");
  copt.SetNameValue("BLOCKSIZE", std::to_string(block_px).c_str());
  copt.SetNameValue("BIGTIFF", "IF_SAFER");
  copt.SetNameValue("NUM_THREADS", "ALL_CPUS");
  return copt;
}

void CopyToCog(std::unique_ptr<GDALDataset> staged, const std::filesystem::path& staged_path,
               const std::filesystem::path& path, const CPLStringList& options,
               const std::string& what) {
  GDALDriver* cog = GetGDALDriverManager()->GetDriverByName("COG");
  if (!cog) FailRaster(path, "GDAL has no COG driver");
  CPLErrorReset();
  std::unique_ptr<GDALDataset> out(
      cog->CreateCopy(path.c_str(), staged.get(), FALSE, options.List(), nullptr, nullptr));
  if (!out || CPLGetLastErrorType() >= CE_Failure) {
    out.reset();
    staged.reset();
    FailRaster(path, what);
  }
  out.reset();
  staged.reset();
  std::filesystem::remove(staged_path);
}

ScopedGdalCacheLimit::ScopedGdalCacheLimit(long long max_bytes) : old_(GDALGetCacheMax64()) {
  GDALSetCacheMax64(std::min<GIntBig>(old_, max_bytes));
}

ScopedGdalCacheLimit::~ScopedGdalCacheLimit() { GDALSetCacheMax64(old_); }

}  // namespace fleetmap::imaging
