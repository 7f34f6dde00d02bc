// One part of the scenario as its own process (posix_spawn), its stdout and stderr in a log file.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vdt::scenario {

class Child {
 public:
  Child(std::string name, const std::filesystem::path& program, const std::vector<std::string>& args,
        const std::filesystem::path& log_file);
  ~Child();  // kills (SIGKILL) and reaps a child that is still running
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  const std::filesystem::path& log_file() const { return log_; }
  bool running();
  // SIGTERM, then waits; the exit code (128 + signal if killed), nullopt if it did not end in time.
  std::optional<int> stop(std::chrono::milliseconds timeout);
  std::optional<int> exit_code() const { return exit_code_; }
  // kill -9 on purpose (a fault step): reaped at once, and from then on its end is not a failure.
  void kill_as_fault();
  bool killed_as_fault() const { return killed_as_fault_; }

 private:
  bool reap(bool block);
  std::string name_;
  std::filesystem::path log_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  bool killed_as_fault_ = false;
};

}  // namespace vdt::scenario
