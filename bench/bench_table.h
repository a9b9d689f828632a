#pragma once
// One row of the table bench/run prints at the end: each benchmark appends
// its headline figures, beside a peer's and their ratio, to the file named
// by $FLEETMAP_BENCH_TABLE (tab-separated), when it is set.
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace fleetmap::bench {

/// printf into a std::string.
inline std::string Format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

/// `benchmark` and `what` name the row; `fleetmap` and `peer` are the two
/// figures (with units), `ratio` how they compare.
inline void TableRow(const std::string& benchmark, const std::string& what,
                     const std::string& fleetmap, const std::string& peer,
                     const std::string& ratio) {
  const char* path = std::getenv("FLEETMAP_BENCH_TABLE");
  if (!path || !*path) return;
  if (FILE* f = std::fopen(path, "a")) {
    std::fprintf(f, "%s\t%s\t%s\t%s\t%s\n", benchmark.c_str(), what.c_str(), fleetmap.c_str(),
                 peer.c_str(), ratio.c_str());
    std::fclose(f);
  }
}

}  // namespace fleetmap::bench
