#pragma once
#include <gtest/gtest.h>

#include <string>

namespace fleetmap::testing_util {

// A small valid mission (a 340 x 220 m square near Belmonte, one vehicle);
// each bad-input test breaks one thing in it.
inline const char* kValid = R"(name: square
field:
  boundary:
    - [40.1890, -3.4840]
    - [40.1890, -3.4800]
    - [40.1910, -3.4800]
    - [40.1910, -3.4840]
  no_fly:
    - name: well
      boundary: [[40.1900, -3.4830], [40.1900, -3.4829], [40.1901, -3.4829]]
  sites:
    - {name: base, position: [40.1889, -3.4841]}
fleet:
  - id: a
    platform: hummingbird
    altitude_m: 20
    speed_mps: 5
    takeoff: base
    batteries: 3
grid:
  front_overlap: 0.6
  side_overlap: 0.4
)";

/// `text` with the first `from` replaced by `to`; a test failure when the
/// fixture has no `from`.
inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "fixture has no '" << from << "'";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// kValid on a 170 x 55 m corner of its square, without the no-fly zone: a
/// flight of a minute, for tests of what a stage does rather than of what
/// it flies (under the sanitizers the whole square's flight takes 45 s).
inline std::string SmallSquare() {
  std::string text = Replace(kValid,
                             "    - [40.1890, -3.4800]\n    - [40.1910, -3.4800]\n"
                             "    - [40.1910, -3.4840]\n",
                             "    - [40.1890, -3.4820]\n    - [40.1895, -3.4820]\n"
                             "    - [40.1895, -3.4840]\n");
  return Replace(text,
                 "  no_fly:\n    - name: well\n      boundary: [[40.1900, -3.4830], [40.1900, "
                 "-3.4829], [40.1901, -3.4829]]\n",
                 "");
}

/// SmallSquare() flown from 40 m: 22 photos, a whole run in seconds, for
/// tests that run the binary several times.
inline std::string HighSmallSquare() { return Replace(SmallSquare(), "altitude_m: 20", "altitude_m: 40"); }

}  // namespace fleetmap::testing_util
