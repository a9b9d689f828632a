#pragma once
#include <chrono>

namespace fleetmap {

/// Seconds of wall time since `start` (steady clock).
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace fleetmap
