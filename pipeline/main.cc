#include <iostream>

#include "pipeline/cli.h"

int main(int argc, char** argv) {
  return fleetmap::pipeline::RunCli(argc, argv, std::cout, std::cerr);
}
