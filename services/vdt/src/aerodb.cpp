// vdt aerodb: the operator's view of the aerodynamic databases. `list` shows what aerodb-service offers and which
// database each twin flies on; `select` asks the twins to fly on another one and waits for each twin's answer
// (swapped, or refused with the reason: unknown database, in flight without --force), so that a script knows
// whether the swap happened from the exit code.
#include <map>
#include <random>
#include <set>

#include "commands.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/msg/json.hpp"

namespace vdt::cli {
namespace {

inline constexpr int kExitRefused = 1;

// What the bus says about databases: offers (durable, so a late joiner sees them at once) and the database each
// twin reports in its state.
class AeroDbView {
 public:
  explicit AeroDbView(bus::Participant& p)
      : offers_(p, bus::topics::aerodb,
                [this](const msg::AeroDbAnnouncement& a, const bus::SampleMeta& m) {
                  std::lock_guard lock(mutex_);
                  if (m.valid_data) offered_[a.db_id().c_str()] = a;
                  else if (m.instance_state == bus::InstanceState::Disposed) offered_.erase(a.db_id().c_str());
                }),
        states_(p, bus::topics::twin_state, [this](const msg::VehicleState& s, const bus::SampleMeta& m) {
          if (!m.valid_data) return;
          std::lock_guard lock(mutex_);
          flying_[s.vehicle_id().c_str()] = s.aerodb_version().c_str();
        }) {}

  std::map<std::string, msg::AeroDbAnnouncement> offered() const {
    std::lock_guard lock(mutex_);
    return offered_;
  }
  std::map<std::string, std::string> flying() const {
    std::lock_guard lock(mutex_);
    return flying_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, msg::AeroDbAnnouncement> offered_;
  std::map<std::string, std::string> flying_;  // vehicle -> id@version
  bus::Reader<msg::AeroDbAnnouncement> offers_;
  bus::Reader<msg::VehicleState> states_;
};

std::chrono::milliseconds ms(double s) { return std::chrono::milliseconds(static_cast<int64_t>(s * 1000)); }

struct ListOptions {
  double wait_s = 2.0;
  bool json = false;
};

int list(const ListOptions& o, Shared& shared) {
  auto participant = join_bus(shared.bus, "aerodb");
  AeroDbView view(participant);
  shared.stop.wait_for(ms(o.wait_s));
  const auto offered = view.offered();
  const auto flying = view.flying();
  LinePrinter out;
  if (o.json) {
    msg::Json j{{"offered", msg::Json::array()}, {"twins", msg::Json::object()}};
    for (const auto& [id, a] : offered) j["offered"].push_back(msg::to_json(a));
    for (const auto& [v, db] : flying) j["twins"][v] = db;
    out.print(j.dump());
    return offered.empty() ? kExitTimeout : 0;
  }
  if (offered.empty()) {
    std::cerr << "vdt aerodb list: no database offered within " << o.wait_s << " s (is aerodb-service running on domain "
              << (shared.bus.domain ? std::to_string(*shared.bus.domain) : "VDT_DOMAIN_ID") << "?)\n";
    return kExitTimeout;
  }
  char line[512];
  std::snprintf(line, sizeof line, "%-20s %-10s %-6s %-24s %10s %-6s %s", "DB_ID", "VERSION", "FORMAT", "CHECKSUM",
                "BYTES", "ACTIVE", "PROVENANCE");
  out.print(line);
  for (const auto& [id, a] : offered) {
    std::snprintf(line, sizeof line, "%-20s %-10s %-6u %-24.24s %10llu %-6s %.120s", id.c_str(), a.version().c_str(),
                  a.format_version(), a.checksum().c_str(), static_cast<unsigned long long>(a.size_bytes()),
                  a.active() ? "yes" : "", a.provenance().c_str());
    out.print(line);
  }
  if (flying.empty()) out.print("no twin state seen");
  for (const auto& [v, db] : flying) out.print("twin " + v + " flies on " + db);
  return 0;
}

struct SelectOptions {
  std::string db_id;
  std::string vehicle = "*";
  std::string operator_id = "vdt";
  bool force = false;
  double timeout_s = 10.0;
};

int select(const SelectOptions& o, Shared& shared) {
  auto participant = join_bus(shared.bus, "aerodb");
  AeroDbView view(participant);
  std::mutex mutex;
  std::vector<msg::Event> answers;
  // A sequence number of its own (the Event answers name it), unlikely to collide with another operator tool's.
  const uint32_t sequence = std::random_device{}() | 1u;
  bus::Reader<msg::Event> events(participant, bus::topics::event, [&](const msg::Event& e, const bus::SampleMeta& m) {
    if (!m.valid_data || e.related_sequence() != sequence) return;
    const std::string code = e.code().c_str();
    if (code != "aerodb.swapped" && code != "aerodb.selection_rejected") return;
    std::lock_guard lock(mutex);
    answers.push_back(e);
  });
  bus::Writer<msg::AeroDbSelection> writer(participant, bus::topics::aerodb_selection);
  const auto deadline = std::chrono::steady_clock::now() + ms(o.timeout_s);
  if (!writer.wait_for_readers(1, ms(o.timeout_s))) {
    std::cerr << "vdt aerodb select: no flight-dynamics reads " << bus::topics::aerodb_selection.name << " within "
              << o.timeout_s << " s\n";
    return kExitTimeout;
  }
  // The twins whose answer to wait for: the one named, or every twin seen flying (a moment to hear them).
  shared.stop.wait_for(std::chrono::milliseconds(500));
  std::set<std::string> expected;
  if (o.vehicle == "*") {
    for (const auto& [v, db] : view.flying()) expected.insert(v);
  } else {
    expected.insert(o.vehicle);
  }
  msg::AeroDbSelection s;
  s.vehicle_id(o.vehicle);
  s.sequence_number(sequence);
  s.stamp_ns(now_ns());
  s.operator_id(o.operator_id);
  s.db_id(o.db_id);
  s.force(o.force);
  if (!writer.write(s)) throw std::runtime_error("Fast DDS refused the selection");

  auto answered = [&] {
    std::lock_guard lock(mutex);
    std::set<std::string> seen;
    for (const auto& e : answers) seen.insert(e.vehicle_id().c_str());
    // A refusal about the whole request (unknown database, twins not started) names the requested vehicle.
    if (seen.count(o.vehicle)) return true;
    if (expected.empty()) return !seen.empty();
    for (const auto& v : expected)
      if (!seen.count(v)) return false;
    return true;
  };
  while (!answered() && std::chrono::steady_clock::now() < deadline && !shared.stop.stop_requested())
    shared.stop.wait_for(std::chrono::milliseconds(50));
  // A short grace for answers of twins this tool had not seen yet.
  if (o.vehicle == "*") shared.stop.wait_for(std::chrono::milliseconds(300));

  std::lock_guard lock(mutex);
  if (answers.empty()) {
    std::cerr << "vdt aerodb select: no twin answered within " << o.timeout_s << " s\n";
    return kExitTimeout;
  }
  int code = 0;
  LinePrinter out;
  for (const auto& e : answers) {
    const bool swapped = std::string(e.code().c_str()) == "aerodb.swapped";
    out.print(std::string(swapped ? "swapped  " : "REFUSED  ") + e.vehicle_id().c_str() + ": " + e.text().c_str());
    if (!swapped) code = kExitRefused;
  }
  return code;
}

}  // namespace

void register_aerodb(CLI::App& root, Shared& shared) {
  auto* cmd = root.add_subcommand("aerodb", "list the aerodynamic databases on offer; fly the twins on another one");
  cmd->require_subcommand(1);
  auto lo = std::make_shared<ListOptions>();
  auto* l = cmd->add_subcommand("list", "the databases aerodb-service offers and the one each twin flies on");
  l->add_option("--wait", lo->wait_s, "seconds to listen")->capture_default_str();
  l->add_flag("--json", lo->json, "one JSON object instead of a table");
  l->callback([&shared, lo] { shared.exit_code = list(*lo, shared); });

  auto so = std::make_shared<SelectOptions>();
  auto* s = cmd->add_subcommand("select", "fly a twin (or every twin) on a database on offer; exit 1 if refused");
  s->add_option("db_id", so->db_id, "the database, as `vdt aerodb list` names it")->required();
  s->add_option("-v,--vehicle", so->vehicle, "the twin, or * for every twin")->capture_default_str();
  s->add_flag("--force", so->force, "swap in flight too (refused otherwise)");
  s->add_option("--operator", so->operator_id, "who asks (in the twin's event)")->capture_default_str();
  s->add_option("--timeout", so->timeout_s, "seconds to wait for the answers")->capture_default_str();
  s->callback([&shared, so] { shared.exit_code = select(*so, shared); });
}

}  // namespace vdt::cli
