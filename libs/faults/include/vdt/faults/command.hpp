// Running a system tool (ip, iptables) to completion and reading what it printed: the fault tools are thin
// wrappers around the kernel's own commands, so that what a test does can be repeated by hand.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace vdt::faults {

class FaultError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CommandResult {
  int exit_code = -1;   // 128 + signal if it was killed
  std::string output;   // stdout and stderr together
};

// Runs argv[0] (looked up on PATH) with its arguments and waits for it.
CommandResult run_command(const std::vector<std::string>& argv);
// The same, throwing FaultError with the command line and its output unless it exited with 0.
std::string must_run(const std::vector<std::string>& argv);
// The command line as a person would type it (for messages).
std::string command_line(const std::vector<std::string>& argv);

}  // namespace vdt::faults
