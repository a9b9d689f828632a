// libFuzzer target: the mission.yaml loader. Any input must either load or
// be refused with a fleetmap::Error (a ConfigError naming the problems);
// a crash, a sanitizer report, a hang or any other exception is a bug.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>

#include "core/error.h"
#include "pipeline/config/config.h"
#include "pipeline/mission_summary.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    // Field files named by the input are looked up in an empty folder.
    const fleetmap::pipeline::Config config = fleetmap::pipeline::LoadConfigFromString(
        yaml, "fuzz.yaml", std::filesystem::temp_directory_path() / "fleetmap_fuzz_empty");
    std::ostringstream summary;
    fleetmap::pipeline::PrintMissionSummary(config, summary);  // what validate prints
  } catch (const fleetmap::Error&) {
  }
  return 0;
}
