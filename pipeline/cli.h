#pragma once
#include <ostream>

namespace fleetmap::pipeline {

/// The fleetmap command line. Returns the process exit code: 0 success,
/// 1 usage error, 2 bad input, 3 I/O failure, 4 a stage failed, 5 a stage
/// that is not built yet.
int RunCli(int argc, const char* const* argv, std::ostream& out,
           std::ostream& err);

}  // namespace fleetmap::pipeline
