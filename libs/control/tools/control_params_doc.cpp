// control-params-doc: writes the autopilot parameter reference (docs/CONTROL_PARAMETERS.md) from the
// parameter tables. Usage: control-params-doc [--output FILE]   (standard output without --output)
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>

#include "vdt/control/gains.hpp"

int main(int argc, char** argv) {
  const std::string text = vdt::control::control_parameters_markdown();
  if (argc == 1) {
    std::cout << text;
    return 0;
  }
  if (argc == 3 && std::strcmp(argv[1], "--output") == 0) {
    std::ofstream out(argv[2], std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::fprintf(stderr, "control-params-doc: cannot write %s\n", argv[2]);
      return 1;
    }
    return 0;
  }
  std::fprintf(stderr, "usage: control-params-doc [--output FILE]\n");
  return 2;
}
