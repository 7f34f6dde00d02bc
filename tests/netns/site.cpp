#include "site.hpp"

#include <fstream>
#include <mutex>
#include <sstream>

#include "vdt/faults/command.hpp"

namespace vdt::netns_test {

void install_to(const fs::path& prefix) {
  // Once per test binary, always afresh: the installation is what the test runs.
  static std::mutex m;
  static bool done = false;
  std::lock_guard lock(m);
  if (done) return;
  faults::must_run({"cmake", "--install", VDT_BINARY_DIR, "--prefix", prefix.string()});
  done = true;
}

Site::Site(const std::string& lab_prefix, fs::path work_dir, fs::path prefix, std::string mode)
    : work_(std::move(work_dir)), prefix_(std::move(prefix)), mode_(std::move(mode)), lab_(lab_prefix) {
  fs::remove_all(work_);
  fs::create_directories(work_);
  for (const auto& h : kSiteHosts) lab_.add_host(h.name, h.address + "/24");
}

Site::~Site() {
  stop_launchers();
  others_.clear();  // SIGKILL what is left; then the lab removes the namespaces
}

fs::path Site::profiles_file() const {
  return mode_ == "secure" ? prefix_ / "etc" / "vdt" / "pki" / "secure_profiles.xml"
                           : prefix_ / "share" / "vdt" / "dds" / "site.xml";
}

std::vector<std::pair<std::string, std::string>> Site::environment(const std::string& profile) const {
  std::vector<std::pair<std::string, std::string>> env{
      {"VDT_DDS_PROFILES", profiles_file().string()},
      {"VDT_DDS_PROFILE", profile.empty() ? observer_profile() : profile}};
  return env;
}

faults::Process& Site::launch(const std::string& host) {
  return launch_file(host, prefix_ / "share" / "vdt" / "hosts" / mode_ / (host + ".yaml"));
}

faults::Process& Site::launch_file(const std::string& host, const fs::path& file) {
  faults::ProcessSpec spec;
  spec.name = "vdt-launch " + host;
  spec.program = prefix_ / "bin" / "vdt-launch";
  spec.args = {"--state-dir", (work_ / host).string(), file.string()};
  spec.netns = lab_.host(host).name();
  spec.log_file = work_ / (host + "-launch.log");
  launchers_.emplace_back(host, std::make_unique<faults::Process>(spec));
  return *launchers_.back().second;
}

faults::Process* Site::launcher(const std::string& host) {
  for (auto& [h, p] : launchers_)
    if (h == host) return p.get();
  return nullptr;
}

faults::Process& Site::start(const std::string& host, const std::string& log, const std::string& program,
                             std::vector<std::string> args, const std::string& profile,
                             std::vector<std::pair<std::string, std::string>> extra_env) {
  faults::ProcessSpec spec;
  spec.name = program + " on " + host;
  spec.program = program.find('/') == std::string::npos ? prefix_ / "bin" / program : fs::path(program);
  spec.args = std::move(args);
  spec.environment = environment(profile);
  for (auto& e : extra_env) spec.environment.push_back(std::move(e));
  spec.netns = lab_.host(host).name();
  spec.log_file = work_ / (log + ".log");
  spec.working_dir = work_;
  others_.push_back(std::make_unique<faults::Process>(spec));
  return *others_.back();
}

std::pair<int, std::string> Site::vdt(const std::string& host, const std::vector<std::string>& args,
                                      const std::string& profile) {
  std::vector<std::string> argv{"ip", "netns", "exec", lab_.host(host).name(), "env"};
  for (const auto& [k, v] : environment(profile)) argv.push_back(k + "=" + v);
  argv.push_back((prefix_ / "bin" / "vdt").string());
  argv.insert(argv.end(), args.begin(), args.end());
  auto r = faults::run_command(argv);
  return {r.exit_code, r.output};
}

std::map<std::string, int> Site::stop_launchers() {
  std::map<std::string, int> codes;
  for (auto it = launchers_.rbegin(); it != launchers_.rend(); ++it)
    codes[it->first] = it->second->stop(SIGTERM, std::chrono::seconds(40));
  launchers_.clear();
  return codes;
}

std::string Site::log_tail(const fs::path& file, size_t bytes) const {
  std::ifstream in(file);
  if (!in) return "(no " + file.string() + ")";
  std::stringstream ss;
  ss << in.rdbuf();
  auto s = ss.str();
  return "--- " + file.string() + "\n" + (s.size() > bytes ? s.substr(s.size() - bytes) : s);
}

std::string Site::all_logs() const {
  std::string out;
  for (const auto& e : fs::recursive_directory_iterator(work_))
    if (e.is_regular_file() && e.path().extension() == ".log") out += log_tail(e.path(), 1500) + "\n";
  return out;
}

std::vector<nlohmann::json> read_json_lines(const fs::path& file) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '{') continue;
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded()) out.push_back(std::move(j));
  }
  return out;
}

}  // namespace vdt::netns_test
