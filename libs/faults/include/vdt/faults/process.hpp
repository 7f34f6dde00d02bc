// A program run as a child of this process, optionally inside a network namespace, with its output in a log
// file: what the launcher supervises and what a fault test freezes, kills and restarts.
#pragma once

#include <sys/types.h>

#include <csignal>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vdt::faults {

struct ProcessSpec {
  std::string name;                // for messages
  std::filesystem::path program;   // a path, or a name looked up on PATH
  std::vector<std::string> args;
  std::vector<std::pair<std::string, std::string>> environment;  // set (or replaced) in the child
  std::string netns;               // "" = this namespace
  std::filesystem::path log_file;  // "" = inherit stdout and stderr
  std::filesystem::path working_dir;  // "" = this one
};

class Process {
 public:
  explicit Process(ProcessSpec spec);  // starts it
  ~Process();                          // SIGKILL and reap if it still runs
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  const ProcessSpec& spec() const { return spec_; }
  pid_t pid() const { return pid_; }
  bool running();
  // Its exit code once it ended (128 + signal if killed).
  std::optional<int> exit_code();
  void signal(int sig);
  void freeze() { signal(SIGSTOP); }  // SIGSTOP: frozen, sockets open, no thread runs
  void thaw() { signal(SIGCONT); }
  // Sends `sig`, waits up to `timeout`, then SIGKILL; the exit code.
  int stop(int sig, std::chrono::milliseconds timeout);
  // Waits for it to end by itself; nullopt if it did not within timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // Starts it again with the same spec (after it ended or was stopped).
  void restart();

 private:
  void start();
  bool reap(bool block);
  ProcessSpec spec_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

// Resolves a program name on PATH (a name with a '/' is returned as given); throws FaultError if not found.
std::filesystem::path find_program(const std::filesystem::path& program);

}  // namespace vdt::faults
