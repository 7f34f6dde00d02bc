#include "vdt/faults/process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sched.h>
#include <thread>

#include "vdt/faults/command.hpp"

extern char** environ;

namespace vdt::faults {

std::filesystem::path find_program(const std::filesystem::path& program) {
  if (program.string().find('/') != std::string::npos) {
    if (access(program.c_str(), X_OK) != 0) throw FaultError("program " + program.string() + " is not executable");
    return program;
  }
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = dirs.find(':', start);
    const std::string dir = dirs.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!dir.empty()) {
      auto candidate = std::filesystem::path(dir) / program;
      if (access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  throw FaultError("program " + program.string() + " not found on PATH");
}

Process::Process(ProcessSpec spec) : spec_(std::move(spec)) {
  spec_.program = find_program(spec_.program);
  start();
}

Process::~Process() {
  if (pid_ > 0 && !exit_code_) {
    ::kill(pid_, SIGKILL);
    reap(true);
  }
}

void Process::start() {
  // Everything the child needs is prepared before fork: between fork and exec only async-signal-safe calls.
  std::vector<std::string> argv_s{spec_.program.string()};
  argv_s.insert(argv_s.end(), spec_.args.begin(), spec_.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::map<std::string, std::string> env;
  for (char** e = environ; e && *e; ++e) {
    std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : spec_.environment) env[k] = v;
  std::vector<std::string> env_s;
  for (const auto& [k, v] : env) env_s.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  int netns_fd = -1;
  if (!spec_.netns.empty()) {
    const std::string path = "/run/netns/" + spec_.netns;
    netns_fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (netns_fd < 0) throw FaultError("network namespace " + spec_.netns + ": " + std::strerror(errno));
  }
  int log_fd = -1;
  if (!spec_.log_file.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(spec_.log_file.parent_path(), ec);
    log_fd = open(spec_.log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      if (netns_fd >= 0) close(netns_fd);
      throw FaultError("log file " + spec_.log_file.string() + ": " + std::strerror(errno));
    }
  }
  const std::string wd = spec_.working_dir.string();
  const pid_t pid = fork();
  if (pid < 0) {
    if (netns_fd >= 0) close(netns_fd);
    if (log_fd >= 0) close(log_fd);
    throw FaultError(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);  // the parent blocks SIGINT/SIGTERM for its signal thread
    setpgid(0, 0);  // its own process group: a Ctrl-C at the terminal reaches the supervisor, which stops it
    if (netns_fd >= 0 && setns(netns_fd, CLONE_NEWNET) != 0) _exit(126);
    if (log_fd >= 0) {
      dup2(log_fd, STDOUT_FILENO);
      dup2(log_fd, STDERR_FILENO);
    }
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    if (!wd.empty() && chdir(wd.c_str()) != 0) _exit(126);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  if (netns_fd >= 0) close(netns_fd);
  if (log_fd >= 0) close(log_fd);
  pid_ = pid;
  exit_code_.reset();
}

bool Process::reap(bool block) {
  if (exit_code_) return true;
  int status = 0;
  pid_t r;
  do {
    r = waitpid(pid_, &status, block ? 0 : WNOHANG);
  } while (r < 0 && errno == EINTR);
  if (r == pid_) {
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  if (r < 0) {
    exit_code_ = -1;  // not our child any more (should not happen)
    return true;
  }
  return false;
}

bool Process::running() { return !reap(false); }

std::optional<int> Process::exit_code() {
  reap(false);
  return exit_code_;
}

void Process::signal(int sig) {
  if (running()) ::kill(pid_, sig);
}

std::optional<int> Process::wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (reap(false)) return exit_code_;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return reap(false) ? exit_code_ : std::nullopt;
}

int Process::stop(int sig, std::chrono::milliseconds timeout) {
  if (!running()) return *exit_code_;
  ::kill(pid_, SIGCONT);  // a frozen process cannot act on a stop request
  ::kill(pid_, sig);
  if (auto rc = wait(timeout)) return *rc;
  ::kill(pid_, SIGKILL);
  reap(true);
  return *exit_code_;
}

void Process::restart() {
  if (running()) throw FaultError(spec_.name + " is still running (pid " + std::to_string(pid_) + ")");
  start();
}

}  // namespace vdt::faults
