#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace fleetmap::imaging {

/// The upper median (element size / 2 in order); NaN for no values.
inline double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace fleetmap::imaging
