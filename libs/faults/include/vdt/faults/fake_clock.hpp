// A clock jump on one process, not the machine: libfaketime (LD_PRELOAD) shifts the process's wall clock by
// an offset read from a file, so the offset can change while the process runs. The monotonic clock is left
// alone (FAKETIME_DONT_FAKE_MONOTONIC), as a real NTP step leaves it.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace vdt::faults {

class FakeClock {
 public:
  // control_file: where the offset is written (created, "+0" at first).
  explicit FakeClock(std::filesystem::path control_file);
  // Add these to the process's environment.
  std::vector<std::pair<std::string, std::string>> environment() const;
  // From now on the process's wall clock reads real time + offset (within about a second: libfaketime
  // re-reads the file at most once a second).
  void set_offset(std::chrono::seconds offset);
  std::chrono::seconds offset() const { return offset_; }

  static std::filesystem::path library();  // throws FaultError if libfaketime is not installed

 private:
  std::filesystem::path file_;
  std::chrono::seconds offset_{0};
};

}  // namespace vdt::faults
