// Numbers in the scenario's progress lines and failure messages: as a person writes them, not
// std::to_string's six decimals ("5 s", "0.05", "20 %").
#pragma once

#include <cstdio>
#include <string>

namespace vdt::scenario {

// Fixed decimals, for measured values ("1.007 s").
inline std::string fixed(double v, int digits = 3) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// The shortest form, for configured values ("5", "0.05", "1.25").
inline std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace vdt::scenario
