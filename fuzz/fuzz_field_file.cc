// libFuzzer target: field files (GeoJSON, KML) read through OGR. Any input
// must give a boundary or a fleetmap::Error naming the file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "fuzz/fuzz_input.h"
#include "core/error.h"
#include "pipeline/config/field_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The first byte picks the format, the rest is the file.
  if (size < 1) return 0;
  const std::filesystem::path path =
      fleetmap::fuzz::WriteInput(data[0] % 2 ? "field.kml" : "field.geojson", data + 1, size - 1);
  try {
    fleetmap::pipeline::ReadFieldFile(path, "");
  } catch (const fleetmap::Error&) {
  }
  std::filesystem::remove(path);
  return 0;
}
