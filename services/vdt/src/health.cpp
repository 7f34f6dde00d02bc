// vdt health: a table of every process on the bus from ServiceHealth. A process is DEAD when its writer's
// liveliness is lost (killed, hung DDS, cut off), STOPPED when it disposed its health on a clean exit, and
// STALE when its liveliness holds but no report came for 3 s (its main loop is stuck).
#include <map>
#include <unistd.h>

#include "commands.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/msg/json.hpp"

namespace vdt::cli {
namespace {

struct Row {
  msg::ServiceHealth last;
  int64_t received_ns = 0;
  uint64_t publisher = 0;
  std::string status = "ALIVE";
};

class HealthTable {
 public:
  void on_sample(const msg::ServiceHealth& h, const bus::SampleMeta& meta) {
    std::lock_guard lock(mutex_);
    auto& row = rows_[h.instance_id().c_str()];
    if (meta.valid_data) {
      row.last = h;
      row.received_ns = meta.reception_stamp_ns;
      row.publisher = meta.publisher_id;
      row.status = "ALIVE";
    } else if (meta.instance_state == bus::InstanceState::Disposed) {
      row.status = "STOPPED";
    } else if (row.status == "ALIVE") {
      row.status = "DEAD";
    }
  }
  void on_writer_lost(uint64_t publisher) {
    std::lock_guard lock(mutex_);
    for (auto& [id, row] : rows_)
      if (row.publisher == publisher && row.status == "ALIVE") row.status = "DEAD";
  }

  void print(bool json, LinePrinter& out) {
    std::lock_guard lock(mutex_);
    const int64_t now = now_ns();
    if (!json) {
      char header[200];
      std::snprintf(header, sizeof header, "%-18s %-8s %-9s %-9s %9s %8s  %s", "SERVICE", "PID", "STATUS", "STATE",
                    "UPTIME_S", "SEEN_S", "DETAIL");
      out.print(header);
    }
    for (auto& [id, row] : rows_) {
      const double seen_s = static_cast<double>(now - row.received_ns) / 1e9;
      if (row.status == "ALIVE" && seen_s > 3.0) row.status = "STALE";
      const std::string state(msg::reflect::enum_name(row.last.state()));
      if (json) {
        msg::Json j{{"instance_id", id},     {"service", row.last.service().c_str()},
                         {"host", row.last.host().c_str()}, {"pid", row.last.pid()},
                         {"status", row.status},  {"state", state.substr(std::string("SERVICE_STATE_").size())},
                         {"uptime_s", row.last.uptime_s()}, {"seen_s", seen_s},
                         {"detail", row.last.detail().c_str()}};
        out.print(j.dump());
      } else {
        char line[512];
        std::snprintf(line, sizeof line, "%-18s %-8d %-9s %-9s %9.1f %8.1f  %s", row.last.service().c_str(),
                      row.last.pid(), row.status.c_str(), state.substr(14).c_str(), row.last.uptime_s(), seen_s,
                      row.last.detail().c_str());
        out.print(line);
      }
    }
  }

 private:
  std::mutex mutex_;
  std::map<std::string, Row> rows_;
};

}  // namespace

void register_health(CLI::App& root, Shared& shared) {
  auto* cmd = root.add_subcommand("health", "show the health of every service on the bus");
  auto wait_s = std::make_shared<double>(2.0);
  auto watch = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  cmd->add_option("-w,--wait", *wait_s, "seconds to listen before printing")->capture_default_str();
  cmd->add_flag("--watch", *watch, "print the table again every second until Ctrl-C");
  cmd->add_flag("--json", *json, "one JSON line per service");
  cmd->callback([&shared, wait_s, watch, json] {
    auto participant = join_bus(shared.bus, "health");
    HealthTable table;
    bus::Reader<msg::ServiceHealth> reader(
        participant, bus::topics::service_health,
        [&](const msg::ServiceHealth& h, const bus::SampleMeta& m) { table.on_sample(h, m); },
        [&](uint64_t publisher) { table.on_writer_lost(publisher); });
    LinePrinter out;
    const bool tty = isatty(STDOUT_FILENO) && !*json;
    if (shared.stop.wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(*wait_s))))
      return;
    do {
      if (*watch && tty) std::cout << "\x1b[H\x1b[2J";
      table.print(*json, out);
      if (*watch && *json) out.print("");
    } while (*watch && !shared.stop.wait_for(std::chrono::seconds(1)));
  });
}

}  // namespace vdt::cli
