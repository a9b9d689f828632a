#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

namespace fleetmap {

/// FNV-1a of `bytes` as 16 hex digits: a cheap, stable fingerprint of an
/// input (the mission file and its field file), not a security hash.
inline std::string DigestHex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace fleetmap
