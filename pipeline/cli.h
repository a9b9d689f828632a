#pragma once
#include <ostream>

namespace fleetmap::pipeline {

/// The fleetmap command line. Returns the process exit code (ExitCode,
/// core/error.h).
int RunCli(int argc, const char* const* argv, std::ostream& out,
           std::ostream& err);

}  // namespace fleetmap::pipeline
