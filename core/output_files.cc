#include "core/output_files.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "core/safe_name.h"

namespace fleetmap {

void ThrowWriteError(const std::filesystem::path& path, const std::string& what) {
  throw Error(ErrorSource::kIo, "cannot write " + path.string() + ": " + what, ExitCode::kIo);
}

void WriteFileAtomic(const std::filesystem::path& path,
                     const std::string& content) {
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) ThrowWriteError(path, ec.message());
  }
  const std::filesystem::path tmp = path.string() + ".partial";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) ThrowWriteError(path, std::strerror(errno));
  const size_t written = std::fwrite(content.data(), 1, content.size(), f);
  const int err = written == content.size() ? 0 : errno;
  if (std::fflush(f) != 0 || err != 0 || std::fclose(f) != 0) {
    const std::string why = std::strerror(err ? err : errno);
    std::filesystem::remove(tmp, ec);
    ThrowWriteError(path, why);
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    ThrowWriteError(path, ec.message());
  }
}

void CheckWritableDir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) ThrowWriteError(dir, ec.message());
  const std::filesystem::path probe = dir / ".fleetmap-write-check";
  FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) ThrowWriteError(dir, std::string("the output folder is not writable: ") + std::strerror(errno));
  std::fclose(f);
  std::filesystem::remove(probe, ec);
}

std::string DiskFullHint(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  std::error_code ec;
  while (!p.empty() && !std::filesystem::exists(p, ec)) p = p.parent_path();
  if (p.empty()) return "";
  const std::filesystem::space_info space = std::filesystem::space(p, ec);
  if (ec || space.available > (1u << 20)) return "";
  return "; the disk is full (" + std::to_string(space.available / 1024) + " KiB free)";
}

}  // namespace fleetmap
