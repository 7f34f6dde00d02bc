// aerodb-service: validates the configured aerodynamic databases and offers them on the bus: an announcement
// (id, version, checksum, active) and the content itself, both durable, so that a late-joining flight-dynamics
// on any host gets the databases and flies on them without a path into this host's files. A file is re-checked
// when it changes on disk; a new version is offered only once it validates. A bad one is refused with the
// reason on the Event topic, and the good version stays in service (health DEGRADED names the bad file).
#include <map>

#include "catalog.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/runtime/service.hpp"

namespace {
using vdt::aerodb_service::Inspection;
using vdt::aerodb_service::Offer;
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
    Source s{db.get_path("path"), db.get<bool>("active", false), db.get<bool>("optional", false)};
    active += s.active ? 1 : 0;
    for (const auto& other : c.sources)
      if (other.path == s.path) db.child("path").fail("database file " + s.path.string() + " is listed twice");
    c.sources.push_back(s);
  }
  if (c.sources.empty()) section.child("databases").fail("list at least one database file");
  if (active > 1) section.child("databases").fail("at most one database can be active");
  if (active == 0) c.sources.front().active = true;
  c.rescan_period_s = section.get_in("rescan_period_s", 0.1, 3600.0, c.rescan_period_s);
  return c;
}

struct Entry {
  Source source;
  Inspection seen;
  std::optional<Offer> live;  // what is in service for this file
};

}  // namespace

int main(int argc, char** argv) {
  Config config;
  vdt::runtime::ServiceDefinition service;
  service.name = "aerodb-service";
  service.description = "aerodb-service: validates aerodynamic databases and offers them on the bus";
  service.configure = [&](const vdt::config::Node& root) { config = read_config(root); };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    vdt::bus::Writer<vdt::msg::AeroDbAnnouncement> announcements(ctx.bus(), vdt::bus::topics::aerodb);
    vdt::bus::Writer<vdt::msg::AeroDbContent> contents(ctx.bus(), vdt::bus::topics::aerodb_content);
    std::vector<Entry> entries;
    auto id_taken = [&](const Entry& self, const std::string& id) {
      for (const auto& e : entries)
        if (&e != &self && e.live && std::string(e.live->announcement.db_id().c_str()) == id) return true;
      return false;
    };
    // Takes a fresh inspection of one file: offers it if good, refuses it (keeping what is live) if not.
    auto update = [&](Entry& e, Inspection fresh) {
      const std::string file = e.source.path.string();
      if (fresh.offer && id_taken(e, fresh.offer->announcement.db_id().c_str())) {
        fresh.error = file + ": database id '" + std::string(fresh.offer->announcement.db_id().c_str()) +
                      "' is already offered from another file";
        fresh.offer.reset();
      }
      if (fresh.offer) {
        if (e.live && e.live->announcement.db_id() != fresh.offer->announcement.db_id()) {
          announcements.dispose(e.live->announcement);
          vdt::msg::AeroDbContent old;
          old.db_id(e.live->announcement.db_id());
          contents.dispose(old);
        }
        // Content first: a reader that sees the announcement can then find the bytes it names.
        contents.write(vdt::aerodb_service::content_of(*fresh.offer));
        announcements.write(fresh.offer->announcement);
        const auto& a = fresh.offer->announcement;
        ctx.log().info("aerodb.offered", {{"file", file}, {"id", std::string(a.db_id().c_str())},
                                          {"version", std::string(a.version().c_str())},
                                          {"checksum", std::string(a.checksum().c_str())},
                                          {"bytes", a.size_bytes()}, {"active", e.source.active}});
        ctx.event(vdt::msg::SEVERITY_INFO, e.live ? "aerodb.updated" : "aerodb.offered",
                  std::string(a.db_id().c_str()) + "@" + a.version().c_str() + " from " + file + " (" +
                      a.checksum().c_str() + ")");
        e.live = fresh.offer;
      } else if (fresh.missing && e.source.optional && !e.live) {
        ctx.log().info("aerodb.absent", {{"file", file}, {"reason", "optional database file not present"}});
      } else {
        const std::string kept = e.live ? "; still offering " + std::string(e.live->announcement.db_id().c_str()) + "@" +
                                              e.live->announcement.version().c_str()
                                        : "";
        ctx.log().error("aerodb.refused", {{"file", file}, {"reason", fresh.error}});
        ctx.event(vdt::msg::SEVERITY_ERROR, "aerodb.refused", fresh.error + kept);
      }
      e.seen = std::move(fresh);
    };
    // The files refused, by name (the health detail is short; each reason is in its aerodb.refused event).
    auto update_health = [&] {
      std::string bad;
      for (const auto& e : entries) {
        if (e.seen.offer || (e.seen.missing && e.source.optional)) continue;
        bad += (bad.empty() ? "refused (see the aerodb.refused events): " : ", ") + e.source.path.filename().string();
      }
      ctx.set_health(bad.empty() ? vdt::msg::SERVICE_STATE_RUNNING : vdt::msg::SERVICE_STATE_DEGRADED, bad);
    };
    entries.reserve(config.sources.size());
    for (const auto& s : config.sources) {
      entries.push_back({s, {}, std::nullopt});
      update(entries.back(), vdt::aerodb_service::inspect(s));
    }
    update_health();
    const auto period = std::chrono::duration<double>(config.rescan_period_s);
    while (!ctx.stop().wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(period))) {
      bool any = false;
      for (auto& e : entries) {
        if (!vdt::aerodb_service::changed_on_disk(e.source, e.seen)) continue;
        update(e, vdt::aerodb_service::inspect(e.source));
        any = true;
      }
      if (any) update_health();
    }
    announcements.wait_for_acknowledgments(std::chrono::seconds(1));
    contents.wait_for_acknowledgments(std::chrono::seconds(1));
    return 0;
  };
  return vdt::runtime::run_service(argc, argv, service);
}
