#include "launch_file.hpp"

#include <unistd.h>

#include <csignal>
#include <set>

namespace vdt::launcher {
namespace fs = std::filesystem;

InstallDirs InstallDirs::of_this_program() {
  InstallDirs d;
  std::error_code ec;
  auto exe = fs::read_symlink("/proc/self/exe", ec);
  d.bin = ec ? fs::current_path() : exe.parent_path();
  d.prefix = d.bin.parent_path();
  // GNUInstallDirs: the configuration of a /usr installation lives in /etc, of any other prefix in prefix/etc.
  d.etc = d.prefix == "/usr" ? fs::path("/etc/vdt") : d.prefix / "etc" / "vdt";
  d.share = d.prefix / "share" / "vdt";
  return d;
}

int signal_number(const config::Node& node) {
  static const std::map<std::string, int> names{{"TERM", SIGTERM}, {"INT", SIGINT}, {"HUP", SIGHUP},
                                                {"QUIT", SIGQUIT}, {"KILL", SIGKILL}};
  auto s = node.as<std::string>();
  if (s.rfind("SIG", 0) == 0) s = s.substr(3);
  auto it = names.find(s);
  if (it == names.end()) node.fail("'" + s + "' is not one of TERM, INT, HUP, QUIT, KILL");
  return it->second;
}

namespace {

struct Expander {
  std::map<std::string, std::string> vars;
  fs::path base;  // the launch file's directory
  std::string text(const config::Node& n) const {
    std::string s = n.as<std::string>();
    std::string out;
    for (size_t i = 0; i < s.size();) {
      if (s[i] == '{') {
        const auto close = s.find('}', i);
        if (close == std::string::npos) n.fail("unclosed '{' in '" + s + "'");
        const auto name = s.substr(i + 1, close - i - 1);
        auto it = vars.find(name);
        if (it == vars.end()) n.fail("unknown variable {" + name + "} (known: prefix bin etc share state host)");
        out += it->second;
        i = close + 1;
      } else {
        out += s[i++];
      }
    }
    return out;
  }
  fs::path path(const config::Node& n) const {
    fs::path p = text(n);
    return p.is_absolute() ? p : (base / p).lexically_normal();
  }
};

}  // namespace

LaunchPlan read_launch_plan(const config::Node& root, const InstallDirs& dirs, const fs::path& launch_dir,
                            std::optional<fs::path> state_dir_override) {
  auto launch = root.child("launch");
  LaunchPlan plan;
  Expander ex;
  ex.base = launch_dir;
  plan.host = launch.get<std::string>("host");
  ex.vars = {{"prefix", dirs.prefix.string()}, {"bin", dirs.bin.string()}, {"etc", dirs.etc.string()},
             {"share", dirs.share.string()}, {"host", plan.host}};
  if (auto n = launch.find("state_dir")) plan.state_dir = ex.path(*n);
  else plan.state_dir = fs::path("/var/lib/vdt") / plan.host;
  if (state_dir_override) plan.state_dir = *state_dir_override;
  ex.vars["state"] = plan.state_dir.string();
  if (auto dds = launch.find("dds")) {
    if (auto p = dds->find("profiles")) plan.dds_profiles = ex.path(*p);
    if (auto p = dds->find("profile")) plan.dds_profile = ex.text(*p);
    if (auto d = dds->find("domain_id")) plan.domain_id = d->as<int>();
  }
  if (auto r = launch.find("restart")) {
    plan.restart.initial_backoff_s = r->get_in("initial_backoff_s", 0.1, 600, plan.restart.initial_backoff_s);
    plan.restart.max_backoff_s = r->get_in("max_backoff_s", plan.restart.initial_backoff_s, 3600, plan.restart.max_backoff_s);
    plan.restart.max_restarts = static_cast<int>(r->get_in("max_restarts", 0, 1000, plan.restart.max_restarts));
    plan.restart.stable_after_s = r->get_in("stable_after_s", 1, 86400, plan.restart.stable_after_s);
  }
  std::vector<ServiceSpec> listed;
  std::map<std::string, config::Node> where;
  auto services = launch.child("services");
  for (const auto& s : services.elements()) {
    ServiceSpec spec;
    spec.name = s.get<std::string>("name");
    if (where.count(spec.name)) s.child("name").fail("service '" + spec.name + "' is listed twice");
    where.emplace(spec.name, s);
    spec.program = ex.text(s.child("program"));
    if (auto a = s.find("args"))
      for (const auto& e : a->elements()) spec.args.push_back(ex.text(e));
    if (auto a = s.find("after"))
      for (const auto& e : a->elements()) spec.after.push_back(e.as<std::string>());
    if (auto e = s.find("environment"))
      for (const auto& k : e->keys()) spec.environment[k] = ex.text(e->child(k));
    if (auto w = s.find("working_dir")) spec.working_dir = ex.path(*w);
    spec.ready = s.get_choice("ready", {"health", "started"}, "health") == "health" ? Readiness::Health
                                                                                   : Readiness::Started;
    spec.ready_timeout_s = s.get_in("ready_timeout_s", 0.1, 3600, spec.ready_timeout_s);
    spec.ready_delay_s = s.get_in("ready_delay_s", 0, 600, spec.ready_delay_s);
    if (auto sig = s.find("stop_signal")) spec.stop_signal = signal_number(*sig);
    spec.stop_timeout_s = s.get_in("stop_timeout_s", 0.1, 600, spec.stop_timeout_s);
    spec.restart = s.get<bool>("restart", true);
    listed.push_back(std::move(spec));
  }
  if (listed.empty()) services.fail("list at least one service");
  // Dependencies first, otherwise in the order written.
  std::set<std::string> placed;
  while (plan.services.size() < listed.size()) {
    bool progress = false;
    for (const auto& s : listed) {
      if (placed.count(s.name)) continue;
      bool ready = true;
      for (const auto& a : s.after) {
        if (!where.count(a)) where.at(s.name).child("after").fail("'" + a + "' is not a service of this file");
        ready = ready && placed.count(a);
      }
      if (ready) {
        plan.services.push_back(s);
        placed.insert(s.name);
        progress = true;
      }
    }
    if (!progress) services.fail("the services' `after` lists form a cycle");
  }
  return plan;
}

}  // namespace vdt::launcher
