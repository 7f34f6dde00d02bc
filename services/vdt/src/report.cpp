// vdt report FILE --out DIR: a flight report of a recording. PNG charts of the VehicleState topics (north,
// east, down velocity and heading over time, twin against physical, per vehicle), and a summary of every
// topic (count, rate, time span) with the recorder's own run information and loss counts, as Markdown and
// JSON.
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>

#include "commands.hpp"
#include "heading_series.hpp"
#include "vdt/mcap/reader.hpp"
#include "vdt/msg/json.hpp"
#include "vdt/plot/plot.hpp"
#include "vdt/recorder/catalog.hpp"
#include "vdt/recorder/cdr.hpp"
#include "vdt/recorder/decode.hpp"

namespace vdt::cli {
namespace {

struct ReportOptions {
  std::string file;
  std::string out_dir;
  std::string vehicle;
};

constexpr std::string_view kTwin = "vdt/twin/vehicle_state";
constexpr std::string_view kPhysical = "vdt/physical/vehicle_state";

// What a track's state was when the recording first and last saw it: whether the recording covers the whole
// flight (disarmed before, landed and disarmed after) is read from these.
struct Moment {
  double t = 0;
  bool armed = false;
  msg::FlightMode flight_mode{};
  msg::LandedState landed_state{};
};

struct Track {
  std::vector<double> t, vn, ve, vd, heading;
  Moment first, last;
};

msg::Json moment_json(const Moment& m) {
  return {{"time_s", m.t},
          {"armed", m.armed},
          {"flight_mode", std::string(msg::reflect::enum_name(m.flight_mode))},
          {"landed_state", std::string(msg::reflect::enum_name(m.landed_state))}};
}

struct TopicSummary {
  std::string type;
  uint64_t count = 0;
  uint64_t first = 0, last = 0;
};

std::string fixed(double v, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

int report(const ReportOptions& o) {
  mcap::Reader reader(o.file);
  std::filesystem::create_directories(o.out_dir);
  const uint64_t t0 = reader.statistics().message_start_time;

  std::map<std::string, TopicSummary> topics;
  std::map<std::pair<std::string, std::string>, Track> tracks;  // (source label, vehicle) -> track
  for (const auto& [id, c] : reader.channels()) {
    auto& s = topics[c.topic];
    if (auto it = reader.schemas().find(c.schema_id); it != reader.schemas().end()) s.type = it->second.name;
  }
  std::vector<recorder::ChannelProblem> problems;
  const auto decodable = recorder::decodable_channels(reader, &problems);
  uint64_t undecodable = 0;
  reader.for_each_message({}, [&](const mcap::MessageView& m) {
    auto& s = topics[m.channel.topic];
    if (s.count == 0) s.first = m.log_time;
    s.last = m.log_time;
    ++s.count;
    const bool twin = m.channel.topic == kTwin, physical = m.channel.topic == kPhysical;
    if (!(twin || physical) || !decodable.count(m.channel.id)) return;
    msg::VehicleState v;
    try {
      recorder::deserialize_cdr(m.data, v);
    } catch (const recorder::CdrError&) {
      ++undecodable;
      return;
    }
    const std::string vehicle = v.vehicle_id().c_str();
    if (!o.vehicle.empty() && vehicle != o.vehicle) return;
    auto& tr = tracks[{twin ? "twin" : "physical", vehicle}];
    tr.t.push_back(static_cast<double>(m.log_time - t0) * 1e-9);
    tr.vn.push_back(v.velocity_ned_mps().x());
    tr.ve.push_back(v.velocity_ned_mps().y());
    tr.vd.push_back(v.velocity_ned_mps().z());
    tr.heading.push_back(heading_deg(v.attitude()));
    const Moment now{tr.t.back(), v.armed(), v.flight_mode(), v.landed_state()};
    if (tr.t.size() == 1) tr.first = now;
    tr.last = now;
  });

  std::vector<std::string> pngs;
  if (!tracks.empty()) {
    struct Quantity {
      std::string file, title, unit;
      std::vector<double> Track::*field;
    };
    const std::vector<Quantity> quantities{
        {"velocity_north.png", "North velocity", "v north [m/s]", &Track::vn},
        {"velocity_east.png", "East velocity", "v east [m/s]", &Track::ve},
        {"velocity_down.png", "Down velocity (positive descending)", "v down [m/s]", &Track::vd},
        {"heading.png", "Heading", "heading [deg]", &Track::heading}};
    std::vector<plot::Chart> stacked;
    std::set<std::string> vehicles;
    for (const auto& [key, tr] : tracks) vehicles.insert(key.second);
    for (const auto& q : quantities) {
      plot::ChartOptions co;
      co.title = q.title + ": twin vs physical";
      co.x.label = "time since start of recording [s]";
      co.y.label = q.unit;
      co.x.min = 0;
      // Headings are unwrapped (a turn through north or south stays one line) and the axis follows the data,
      // which may then run past 360 degrees on a flight that circles.
      if (q.field == &Track::heading) co.y.label = "heading [deg, unwrapped]";
      plot::Chart chart(co);
      // Twin first in the legend, then physical, each in vehicle order.
      std::vector<std::pair<const std::pair<std::string, std::string>*, const Track*>> ordered;
      for (const auto* source : {"twin", "physical"})
        for (const auto& [k, t] : tracks)
          if (k.first == source) ordered.emplace_back(&k, &t);
      // Every line starts on the turn of the first one's first heading, so twin and aircraft stay comparable.
      const double heading_reference = ordered.empty() || ordered.front().second->heading.empty()
                                           ? 0.0
                                           : ordered.front().second->heading.front();
      for (const auto& [key_ptr, tr_ptr] : ordered) {
        const auto& key = *key_ptr;
        const auto& tr = *tr_ptr;
        plot::Series s;
        s.label = key.first + " " + key.second;
        // Per vehicle a pair of colours: twin blue, physical orange for the first vehicle, and so on.
        const size_t v = static_cast<size_t>(std::distance(vehicles.begin(), vehicles.find(key.second)));
        s.color = plot::palette(2 * v + (key.first == "twin" ? 0 : 1));
        s.x = tr.t;
        s.y = q.field == &Track::heading ? unwrap_degrees(tr.heading, heading_reference) : tr.*(q.field);
        chart.add(std::move(s));
      }
      const auto path = std::filesystem::path(o.out_dir) / q.file;
      chart.save_png(path);
      pngs.push_back(path.filename().string());
      stacked.push_back(chart);
    }
    const auto all = std::filesystem::path(o.out_dir) / "vehicle_state.png";
    plot::save_stacked_png(stacked, all);
    pngs.push_back(all.filename().string());
  }

  // Summary: JSON for machines, Markdown for people.
  msg::Json j;
  j["file"] = o.file;
  j["size_bytes"] = std::filesystem::file_size(o.file);
  const auto& st = reader.statistics();
  j["messages"] = st.message_count;
  j["start_time_ns"] = st.message_start_time;
  j["end_time_ns"] = st.message_end_time;
  const double span =
      st.message_count ? static_cast<double>(st.message_end_time - st.message_start_time) * 1e-9 : 0;
  j["duration_s"] = span;
  j["topics"] = msg::Json::object();
  for (const auto& [name, s] : topics) {
    const double tspan = s.count > 1 ? static_cast<double>(s.last - s.first) * 1e-9 : 0.0;
    j["topics"][name] = {{"type", s.type},
                         {"messages", s.count},
                         {"first_log_time_ns", s.first},
                         {"last_log_time_ns", s.last},
                         {"span_s", tspan},
                         {"rate_hz", tspan > 0 ? static_cast<double>(s.count - 1) / tspan : 0.0}};
  }
  j["metadata"] = msg::Json::object();
  for (const auto& m : reader.metadata()) j["metadata"][m.name] = m.metadata;
  j["clean_stop"] = j["metadata"].contains("vdt.recorder.summary");
  j["plots"] = pngs;
  j["vehicle_tracks"] = msg::Json::array();
  for (const auto& [key, tr] : tracks)
    j["vehicle_tracks"].push_back(
        {{"source", key.first},
         {"vehicle_id", key.second},
         {"samples", tr.t.size()},
         {"first", moment_json(tr.first)},
         {"last", moment_json(tr.last)}});
  j["undecodable_messages"] = undecodable;
  for (const auto& p : problems) j["undecodable_topics"][p.topic] = p.reason;
  const auto json_path = std::filesystem::path(o.out_dir) / "summary.json";
  std::ofstream(json_path) << j.dump(2) << "\n";

  std::ofstream md(std::filesystem::path(o.out_dir) / "summary.md");
  md << "# Recording report\n\n"
     << "- file: `" << o.file << "` (" << std::filesystem::file_size(o.file) << " bytes)\n"
     << "- messages: " << st.message_count << " over " << fixed(span, 3) << " s\n"
     << "- stopped cleanly: "
     << (j["clean_stop"].get<bool>() ? "yes" : "no (no recorder summary; cut or recovered file)") << "\n";
  if (j["metadata"].contains("vdt.recorder.run")) {
    const auto& run = j["metadata"]["vdt.recorder.run"];
    md << "- recorder " << run.value("recorder_version", "?") << " on " << run.value("host", "?")
       << ", domain " << run.value("domain_id", "?") << ", started " << run.value("start_time_utc", "?")
       << "\n";
  }
  if (j["metadata"].contains("vdt.recorder.summary")) {
    const auto& sum = j["metadata"]["vdt.recorder.summary"];
    md << "- stopped " << sum.value("stop_time_utc", "?") << "; hosts seen: " << sum.value("hosts", "?")
       << "; not recorded: overflow " << sum.value("total.overflow", "?") << ", lost "
       << sum.value("total.lost", "?") << ", rejected " << sum.value("total.rejected", "?") << "\n";
  }
  md << "\n| topic | type | messages | rate [Hz] | span [s] |\n|---|---|---:|---:|---:|\n";
  for (const auto& [name, s] : j["topics"].items())
    md << "| `" << name << "` | " << s["type"].get<std::string>() << " | " << s["messages"].get<uint64_t>()
       << " | " << fixed(s["rate_hz"].get<double>(), 2) << " | " << fixed(s["span_s"].get<double>(), 3)
       << " |\n";
  if (!pngs.empty()) {
    md << "\n## Vehicle state\n\n";
    for (const auto& p : pngs) md << "![" << p << "](" << p << ")\n\n";
  } else {
    md << "\nNo VehicleState on " << kTwin << " or " << kPhysical << ": no charts.\n";
  }
  md.close();
  if (!md) throw std::runtime_error("vdt report: cannot write " + o.out_dir + "/summary.md");

  std::cout << "report of " << o.file << " in " << o.out_dir << ": summary.md, summary.json";
  for (const auto& p : pngs) std::cout << ", " << p;
  std::cout << "\n";
  return 0;
}

}  // namespace

void register_report(CLI::App& root, Shared& shared) {
  auto o = std::make_shared<ReportOptions>();
  auto* cmd = root.add_subcommand("report", "charts (PNG) and a summary (Markdown, JSON) of a recording");
  cmd->add_option("file", o->file, "the MCAP recording")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out_dir, "directory for the report")->required();
  cmd->add_option("-v,--vehicle", o->vehicle, "only this vehicle_id");
  cmd->callback([&shared, o] { shared.exit_code = report(*o); });
}

}  // namespace vdt::cli
