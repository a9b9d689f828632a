#pragma once
// The fuzzers that test file readers write each input to a file first.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace fleetmap::fuzz {

/// This process's own folder under the temp directory, made on first use
/// and removed when the process exits normally.
class InputDir {
 public:
  InputDir()
      : dir_(std::filesystem::temp_directory_path() /
             ("fleetmap_fuzz_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~InputDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

/// Writes `size` bytes at `data` to `name` in this process's own folder
/// and returns the file's path.
inline std::filesystem::path WriteInput(const std::string& name, const uint8_t* data,
                                        size_t size) {
  static const InputDir dir;
  const std::filesystem::path path = dir.path() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace fleetmap::fuzz
