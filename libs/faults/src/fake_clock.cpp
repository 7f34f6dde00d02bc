#include "vdt/faults/fake_clock.hpp"

#include <fstream>

#include "vdt/faults/command.hpp"

namespace vdt::faults {

std::filesystem::path FakeClock::library() {
  // The MT variant: every service is multi-threaded.
  for (const char* p : {"/usr/lib/x86_64-linux-gnu/faketime/libfaketimeMT.so.1",
                        "/usr/lib/aarch64-linux-gnu/faketime/libfaketimeMT.so.1", "/usr/lib/faketime/libfaketimeMT.so.1"})
    if (std::filesystem::exists(p)) return p;
  throw FaultError("libfaketime is not installed (Debian package faketime)");
}

FakeClock::FakeClock(std::filesystem::path control_file) : file_(std::move(control_file)) {
  library();
  set_offset(std::chrono::seconds(0));
}

std::vector<std::pair<std::string, std::string>> FakeClock::environment() const {
  return {{"LD_PRELOAD", library().string()},
          {"FAKETIME_TIMESTAMP_FILE", file_.string()},
          {"FAKETIME_CACHE_DURATION", "1"},
          {"FAKETIME_DONT_FAKE_MONOTONIC", "1"}};
}

void FakeClock::set_offset(std::chrono::seconds offset) {
  const auto tmp = file_.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw FaultError("cannot write " + tmp);
    out << (offset.count() >= 0 ? "+" : "") << offset.count() << "\n";  // seconds (libfaketime: no suffix)
  }
  std::filesystem::rename(tmp, file_);  // the process reads either the old offset or the new one
  offset_ = offset;
}

}  // namespace vdt::faults
