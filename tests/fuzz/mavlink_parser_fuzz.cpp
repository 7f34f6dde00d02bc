// libFuzzer entry point for vdt::mavlink's stream parser (build with -DVDT_FUZZ=ON and clang; see
// docs/MAVLINK.md). Any violated invariant aborts, which libFuzzer reports as a crash with the input saved.

#include <cstdio>
#include <cstdlib>

#include "mavlink_parser_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (const auto problem = vdt::mavlink::fuzz::check_parser_input(std::span(data, size))) {
    std::fprintf(stderr, "mavlink parser invariant violated: %s\n", problem->c_str());
    std::abort();
  }
  return 0;
}
