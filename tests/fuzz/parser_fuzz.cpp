// libFuzzer entry point for one of the parsers of parser_checks.hpp, chosen at compile time by
// VDT_FUZZ_CHECK (build with -DVDT_FUZZ=ON and clang; docs/FUZZING.md). A violated invariant aborts, which
// libFuzzer reports as a crash with the input saved.
#include <cstdio>
#include <cstdlib>

#include "parser_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (const auto problem = vdt::fuzz::VDT_FUZZ_CHECK(std::span(data, size))) {
    std::fprintf(stderr, "parser invariant violated: %s\n", problem->c_str());
    std::abort();
  }
  return 0;
}
