// The machine's load average as "1-min 5-min 15-min", printed by the render benchmarks beside their figures: on
// the shared 2-core machine other work halves wall-clock results, and a reader must see how loaded it was.
#pragma once

#include <stdlib.h>

#include <cstdio>
#include <string>

namespace vdt::bench {

inline std::string load_average() {
  double l[3] = {0, 0, 0};
  if (getloadavg(l, 3) != 3) return "?";
  char b[64];
  std::snprintf(b, sizeof b, "%.2f %.2f %.2f", l[0], l[1], l[2]);
  return b;
}

}  // namespace vdt::bench
