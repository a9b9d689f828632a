#pragma once
#include <malloc.h>
#include <sys/resource.h>

namespace fleetmap {

/// The process's peak resident memory so far, MB.
inline double PeakMemoryMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

/// Hands the heap's free pages back to the system (glibc's malloc_trim).
/// After a large step frees much (the descriptors after matching, a bundle
/// pass), the next step otherwise grows the resident memory by what it
/// cannot fit in the freed, fragmented space: at 3 066 photos the bundle's
/// second pass grew it by 280 MB more than its first.
inline void ReleaseFreedMemory() { malloc_trim(0); }

}  // namespace fleetmap
