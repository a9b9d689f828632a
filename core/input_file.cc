#include "core/input_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "core/text_format.h"

namespace fleetmap {
namespace {

std::string Mebibytes(std::uintmax_t bytes) {
  return Fixed(static_cast<double>(bytes) / (1 << 20), bytes < (10u << 20) ? 1 : 0) + " MiB";
}

}  // namespace

std::optional<std::string> InputFileProblem(const std::filesystem::path& path,
                                            std::uintmax_t limit_bytes) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return "cannot be read (" + std::string(std::strerror(errno)) + ")";
  if (S_ISDIR(st.st_mode)) return std::string("is a folder, not a file");
  if (S_ISFIFO(st.st_mode)) return std::string("is a FIFO (a named pipe), not a file");
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return std::string("is a device, not a file");
  if (S_ISSOCK(st.st_mode)) return std::string("is a socket, not a file");
  if (!S_ISREG(st.st_mode)) return std::string("is not a regular file");
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > limit_bytes) {
    return "is " + Mebibytes(size) + ", more than the " + Mebibytes(limit_bytes) +
           " fleetmap reads of such a file";
  }
  return std::nullopt;
}

void RequireInputFile(const std::filesystem::path& path, std::uintmax_t limit_bytes,
                      const std::string& what, ErrorSource source) {
  if (const std::optional<std::string> why = InputFileProblem(path, limit_bytes)) {
    throw Error(source, path.string() + ": " + what + " " + *why, ExitCode::kBadInput);
  }
}

void RequireInputFileIfPresent(const std::filesystem::path& path, std::uintmax_t limit_bytes,
                               const std::string& what, ErrorSource source) {
  struct stat st {};
  if (path.empty() || (lstat(path.c_str(), &st) != 0 && errno == ENOENT)) return;
  RequireInputFile(path, limit_bytes, what, source);
}

}  // namespace fleetmap
