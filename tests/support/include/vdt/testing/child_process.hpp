// A program started by a test as a real process: its output captured, stopped by signal, killed and reaped
// when the test ends whatever happens.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vdt::testing {

class ChildProcess {
 public:
  // Starts program with args; stdout and stderr go to files in a fresh temporary directory.
  ChildProcess(const std::filesystem::path& program, std::vector<std::string> args,
               std::map<std::string, std::string> extra_env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const;
  // Waits for the exit; the exit code, or 128 + signal; nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  bool running();
  std::string stdout_text() const;
  std::string stderr_text() const;
  // Waits until stdout or stderr contains text; false on timeout.
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::filesystem::path dir_;
};

// The build tree's programs.
std::filesystem::path program_path(const std::string& name);

// Runs a program to completion; returns {exit code, stdout, stderr}.
struct RunResult {
  int exit_code;
  std::string out;
  std::string err;
};
RunResult run_program(const std::filesystem::path& program, std::vector<std::string> args,
                      std::chrono::milliseconds timeout = std::chrono::seconds(30),
                      std::map<std::string, std::string> extra_env = {});

// The test's DDS domain (VDT_DOMAIN_ID, set per test binary by CTest).
int test_domain_id();

// Removes the Fast DDS shared-memory segments of the test's domain that no live process holds.
void clean_shared_memory(int domain_id);

}  // namespace vdt::testing
