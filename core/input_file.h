#pragma once
// What fleetmap reads is a file, of a size with a bound: every input is
// checked for its kind and size before it is opened, so that a FIFO does
// not block the run forever and /dev/zero does not fill the memory.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/error.h"

namespace fleetmap {

/// The largest input of each kind fleetmap reads, bytes (docs/outputs.md):
/// far above any real one, far below what a mistake (a disk image named
/// mission.yaml) would be.
inline constexpr std::uintmax_t kMaxMissionFileBytes = 16ull << 20;   // YAML: kilobytes
inline constexpr std::uintmax_t kMaxFieldFileBytes = 512ull << 20;    // GeoJSON, KML, GPKG, GML
inline constexpr std::uintmax_t kMaxSidecarFileBytes = 64ull << 20;   // geo.txt, gcp_list.txt, markers.csv
inline constexpr std::uintmax_t kMaxPhotoFileBytes = 1ull << 30;      // one photo

/// Why `path` cannot be read as an input of at most `limit_bytes`: it does
/// not exist, or is a folder, a FIFO, a device or a socket (a link is
/// followed), or is larger; nullopt when it is a regular file within the
/// limit. Never opens the file.
std::optional<std::string> InputFileProblem(const std::filesystem::path& path,
                                            std::uintmax_t limit_bytes);

/// fleetmap::Error (exit 2, from `source`) naming `path`, `what` it is
/// ("the mission file") and InputFileProblem's reason, when there is one.
void RequireInputFile(const std::filesystem::path& path, std::uintmax_t limit_bytes,
                      const std::string& what, ErrorSource source);

/// RequireInputFile for an input that may be absent: nothing when `path`
/// is empty or there is no entry of that name (a dangling link is there).
void RequireInputFileIfPresent(const std::filesystem::path& path, std::uintmax_t limit_bytes,
                               const std::string& what, ErrorSource source);

}  // namespace fleetmap
