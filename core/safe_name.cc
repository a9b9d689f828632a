#include "core/safe_name.h"

#include <algorithm>
#include <array>
#include <cstdio>

#include "core/error.h"
#include "core/text_format.h"

namespace fleetmap {
namespace {

// The stems of the files fleetmap writes beside per-vehicle files, and the
// device names Windows will not create (a map folder is often copied there).
constexpr std::array<const char*, 31> kReserved = {
    "metrics", "cameras", "waypoints", "partition", "paths",  "mission", "summary", "timing",
    "truth",   "gcp_list", "geo",      "markers",   "index",  "quality", "mosaic",  "con",
    "prn",     "aux",     "nul",       "com1",      "com2",   "com3",    "com4",    "com5",
    "com6",    "com7",    "com8",      "com9",      "lpt1",   "lpt2",    "lpt3"};

bool Allowed(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

}  // namespace

std::string FoldCase(const std::string& name) {
  std::string s = name;
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c; });
  return s;
}

std::string SafeNameProblem(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.size() > 32) return "is " + std::to_string(name.size()) + " characters long";
  for (unsigned char c : name) {
    if (Allowed(c)) continue;
    char shown[16];
    if (c >= 0x21 && c < 0x7f) {
      std::snprintf(shown, sizeof shown, "'%c'", c);
    } else {
      std::snprintf(shown, sizeof shown, "byte 0x%02x", c);
    }
    return std::string("holds ") + shown;
  }
  const std::string folded = FoldCase(name);
  for (const char* r : kReserved) {
    if (folded == r) {
      return std::string("is a name fleetmap or Windows keeps for itself ('") + r + "')";
    }
  }
  return "";
}

std::filesystem::path OutputPath(const std::filesystem::path& dir, const std::string& name) {
  const bool plain = !name.empty() && name != "." && name != ".." &&
                     name.find('/') == std::string::npos && name.find('\0') == std::string::npos;
  if (!plain) {
    throw Error(ErrorSource::kIo, "refusing to write '" + Printable(name) + "' in " + dir.string() +
                          ": not a plain file name inside the output folder", ExitCode::kIo);
  }
  return dir / name;
}

}  // namespace fleetmap
