// libFuzzer target: field files (GeoJSON, KML) read through OGR. Any input
// must give a boundary or a fleetmap::Error naming the file.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "mission/error.h"
#include "pipeline/field_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("fleetmap_fuzz_field_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  if (size < 1) return 0;
  const std::filesystem::path path = dir / (data[0] % 2 ? "field.kml" : "field.geojson");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    fleetmap::pipeline::ReadFieldFile(path, "");
  } catch (const fleetmap::Error&) {
  }
  std::filesystem::remove(path);
  return 0;
}
