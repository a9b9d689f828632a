#include <exception>
#include <iostream>

#include "pipeline/cli.h"
#include "pipeline/interrupt.h"

int main(int argc, char** argv) {
  // RunCli turns every failure into one error line; this is the last guard,
  // so that fleetmap never ends on an uncaught exception.
  try {
    // Every line of the log reaches its file as it is written, so that a
    // run that is stopped leaves what it did (it left a 0-byte log).
    std::cout << std::unitbuf;
    fleetmap::pipeline::InstallInterruptHandlers();
    return fleetmap::pipeline::RunCli(argc, argv, std::cout, std::cerr);
  } catch (...) {
    std::cerr << "error: internal: an exception outside the stages (a fleetmap bug)\n";
    return 4;
  }
}
