#include <exception>
#include <iostream>

#include "pipeline/cli.h"

int main(int argc, char** argv) {
  // RunCli turns every failure into one error line; this is the last guard,
  // so that fleetmap never ends on an uncaught exception.
  try {
    return fleetmap::pipeline::RunCli(argc, argv, std::cout, std::cerr);
  } catch (...) {
    std::cerr << "error: internal: an exception outside the stages (a fleetmap bug)\n";
    return 4;
  }
}
