// aerodb-service: validates the configured aerodynamic databases and announces them on the bus (durable, so
// a late-joining flight-dynamics learns the current one). A file that fails validation is never announced:
// it is reported as an Event and the service's health turns DEGRADED naming it. Files are re-checked when
// they change on disk; an announcement is withdrawn (disposed) when its file turns bad.
#include <map>

#include "catalog.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/runtime/service.hpp"

namespace {
using vdt::aerodb_service::Entry;
using vdt::aerodb_service::Source;

struct Config {
  std::vector<Source> sources;
  double rescan_period_s = 2.0;
};

Config read_config(const vdt::config::Node& root) {
  Config c;
  auto section = root.child("aerodb");
  int active = 0;
  for (const auto& db : section.child("databases").elements()) {
    Source s{db.get_path("path"), db.get<bool>("active", false)};
    active += s.active ? 1 : 0;
    c.sources.push_back(s);
  }
  if (c.sources.empty()) section.child("databases").fail("list at least one database file");
  if (active > 1) section.child("databases").fail("at most one database can be active");
  if (active == 0) c.sources.front().active = true;
  c.rescan_period_s = section.get_in("rescan_period_s", 0.1, 3600.0, c.rescan_period_s);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  Config config;
  vdt::runtime::ServiceDefinition service;
  service.name = "aerodb-service";
  service.description = "aerodb-service: validates aerodynamic databases and announces them on the bus";
  service.configure = [&](const vdt::config::Node& root) { config = read_config(root); };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    vdt::bus::Writer<vdt::msg::AeroDbAnnouncement> writer(ctx.bus(), vdt::bus::topics::aerodb);
    std::vector<Entry> entries;
    auto publish = [&](Entry& fresh, const Entry* previous) {
      const std::string file = fresh.source.path.string();
      if (fresh.announcement) {
        writer.write(*fresh.announcement);
        ctx.log().info("aerodb.announced", {{"file", file},
                                            {"id", std::string(fresh.announcement->db_id().c_str())},
                                            {"version", std::string(fresh.announcement->version().c_str())},
                                            {"checksum", std::string(fresh.announcement->checksum().c_str())},
                                            {"active", fresh.source.active}});
      } else {
        if (previous && previous->announcement) writer.dispose(*previous->announcement);
        ctx.log().error("aerodb.invalid", {{"file", file}, {"reason", fresh.error}});
        ctx.event(vdt::msg::SEVERITY_ERROR, "aerodb.invalid", fresh.error);
      }
    };
    auto update_health = [&] {
      std::string bad;
      for (const auto& e : entries)
        if (!e.announcement) bad += (bad.empty() ? "" : "; ") + e.error;
      ctx.set_health(bad.empty() ? vdt::msg::SERVICE_STATE_RUNNING : vdt::msg::SERVICE_STATE_DEGRADED, bad);
    };
    for (const auto& s : config.sources) {
      entries.push_back(vdt::aerodb_service::inspect(s));
      publish(entries.back(), nullptr);
    }
    update_health();
    const auto period = std::chrono::duration<double>(config.rescan_period_s);
    while (!ctx.stop().wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(period))) {
      bool any = false;
      for (auto& e : entries) {
        if (!vdt::aerodb_service::changed_on_disk(e)) continue;
        Entry fresh = vdt::aerodb_service::inspect(e.source);
        publish(fresh, &e);
        e = std::move(fresh);
        any = true;
      }
      if (any) update_health();
    }
    return 0;
  };
  return vdt::runtime::run_service(argc, argv, service);
}
