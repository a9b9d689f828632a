#pragma once
#include <functional>

namespace fleetmap {

/// Called by long stages as work completes: `done` of `total` units. May be
/// called from several threads; may be empty.
using ProgressFn = std::function<void(long long done, long long total)>;

}  // namespace fleetmap
