// The fleet run's report: a row per vehicle (setpoint rate, twin -> setpoint latency, sync error), the fleet's
// worst case of each, the faults with how every other vehicle flew through them, `vdt report` plots for the
// first few vehicles (and every faulted one), the renderer's frames, and every failure named.
#include <fstream>
#include <limits>

#include "fleet_runner.hpp"
#include "text.hpp"

namespace vdt::scenario {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// Unmeasured figures (the metrics' -1) as n/a.
std::string cell(const nlohmann::json& v, int digits = 3) { return vdt::scenario::shown(v, digits, true); }

// The vehicle with the lowest (or highest) value of `key` ("a.b" for a nested one); negatives mean unmeasured.
nlohmann::json worst_of(const nlohmann::json& per_vehicle, const std::string& key, const std::string& sub, bool lowest) {
  double best = lowest ? std::numeric_limits<double>::infinity() : -1.0;
  std::string who;
  for (const auto& v : per_vehicle) {
    const auto& x = sub.empty() ? v[key] : v[key][sub];
    if (!x.is_number()) continue;
    const double d = x.get<double>();
    if (d < 0) continue;
    if (lowest ? d < best : d > best) {
      best = d;
      who = v["vehicle_id"].get<std::string>();
    }
  }
  if (who.empty()) return {{"value", -1.0}, {"vehicle_id", nullptr}};
  return {{"value", best}, {"vehicle_id", who}};
}
}  // namespace

nlohmann::json FleetRunner::fleet_summary(nlohmann::json& per_vehicle) {
  nlohmann::json w;
  w["vehicles"] = per_vehicle.size();
  w["setpoint_rate_hz"] = worst_of(per_vehicle, "setpoint_rate_hz", "", true);
  w["setpoint_rate_min_1s_hz"] = worst_of(per_vehicle, "setpoint_rate_min_1s_hz", "", true);
  w["twin_to_setpoint_latency_p50_ms"] = worst_of(per_vehicle, "twin_to_setpoint_latency_ms", "p50", false);
  w["twin_to_setpoint_latency_p99_ms"] = worst_of(per_vehicle, "twin_to_setpoint_latency_ms", "p99", false);
  w["twin_to_setpoint_latency_max_ms"] = worst_of(per_vehicle, "twin_to_setpoint_latency_ms", "max", false);
  w["sync_position_error_rms_m"] = worst_of(per_vehicle, "sync_position_error_m", "rms", false);
  w["sync_position_error_max_m"] = worst_of(per_vehicle, "sync_position_error_m", "max", false);
  w["sync_velocity_error_rms_mps"] = worst_of(per_vehicle, "sync_velocity_error_mps", "rms", false);
  // "Every vehicle at 30 Hz": every engaged second of every vehicle not hit by a fault had its 30 setpoints
  // (29 allowed: a second boundary can fall between two of them).
  int at_rate = 0, judged = 0;
  for (auto& v : per_vehicle) {
    if (!v["faults"].empty()) continue;
    ++judged;
    if (v["setpoint_rate_min_1s_hz"].get<double>() >= 29.0) ++at_rate;
  }
  w["vehicles_judged_for_rate"] = judged;
  w["vehicles_at_30hz_every_second"] = at_rate;
  return w;
}

void FleetRunner::write_report(const nlohmann::json& per_vehicle, const nlohmann::json& worst) {
  nlohmann::json j;
  j["fleet"] = {{"count", fleet_.count},
                {"id_prefix", fleet_.id_prefix},
                {"spacing_ned_m", {fleet_.spacing_ned_m[0], fleet_.spacing_ned_m[1], fleet_.spacing_ned_m[2]}}};
  j["run_dir"] = run_dir_.string();
  j["vehicles"] = per_vehicle;
  j["worst"] = worst;
  if (!renderer_.is_null()) j["vr_renderer"] = renderer_;
  fs::path recording;
  if (fs::exists(run_dir_ / "recording"))
    for (const auto& e : fs::directory_iterator(run_dir_ / "recording"))
      if (e.path().extension() == ".mcap") recording = e.path();
  std::vector<std::string> plotted;
  if (recording.empty()) {
    failures_.push_back("no recording in " + (run_dir_ / "recording").string());
  } else {
    j["recording"] = recording.string();
    for (const auto& v : vehicles_) {
      if (v->index > fleet_.report_plots_max && v->faults.empty()) continue;
      const fs::path out = run_dir_ / "report" / v->id;
      Child report("vdt report", bin_dir_ / "vdt",
                   {"report", recording.string(), "--vehicle", v->id, "--out", out.string()},
                   run_dir_ / ("vdt-report-" + v->id + ".log"));
      const auto end = Clock::now() + 120s;
      while (report.running() && Clock::now() < end) std::this_thread::sleep_for(50ms);
      const auto rc = report.running() ? std::nullopt : report.exit_code();
      if (rc != 0) failures_.push_back("vdt report for " + v->id + " failed (log vdt-report-" + v->id + ".log)");
      plotted.push_back(v->id);
    }
    j["plots"] = {{"dir", (run_dir_ / "report").string()}, {"vehicles", plotted}};
  }
  j["failures"] = failures_;
  j["passed"] = failures_.empty();
  std::ofstream(run_dir_ / "scenario_summary.json") << j.dump(2) << "\n";

  std::ofstream md(run_dir_ / "scenario_summary.md");
  md << "# Fleet scenario: " << fleet_.count << " vehicles (" << fleet_.id_prefix << "1.." << fleet_.id_prefix
     << fleet_.count << ")\n\n"
     << "| vehicle | sysid | engaged s | setpoint rate mean / lowest s | latency p50 / p99 / max ms | "
        "position sync RMS / max m | velocity sync RMS m/s | failures |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < per_vehicle.size(); ++i) {
    const auto& m = per_vehicle[i];
    const auto& lat = m["twin_to_setpoint_latency_ms"];
    md << "| " << m["vehicle_id"].get<std::string>() << (m["faults"].empty() ? "" : " (fault)") << " | "
       << cell(m["sysid"]) << " | " << cell(m["engaged_window_s"], 1) << " | " << cell(m["setpoint_rate_hz"], 2)
       << " / " << cell(m["setpoint_rate_min_1s_hz"], 0) << " | " << cell(lat["p50"], 2) << " / "
       << cell(lat["p99"], 2) << " / " << cell(lat["max"], 2) << " | " << cell(m["sync_position_error_m"]["rms"], 2)
       << " / " << cell(m["sync_position_error_m"]["max"], 2) << " | " << cell(m["sync_velocity_error_mps"]["rms"], 2)
       << " | " << vehicles_[i]->failures.size() << " |\n";
  }
  if (!worst.is_null()) {
    auto row = [&](const char* what, const char* key, int digits, const char* unit) {
      const auto& x = worst[key];
      md << "| " << what << " | " << cell(x["value"], digits) << " " << unit << " | " << cell(x["vehicle_id"]) << " |\n";
    };
    md << "\n## The fleet's worst case\n\n| measure | value | vehicle |\n|---|---|---|\n";
    row("lowest mean setpoint rate", "setpoint_rate_hz", 2, "Hz");
    row("lowest setpoints in one engaged second", "setpoint_rate_min_1s_hz", 0, "");
    row("highest twin -> setpoint latency p99", "twin_to_setpoint_latency_p99_ms", 2, "ms");
    row("highest twin -> setpoint latency max", "twin_to_setpoint_latency_max_ms", 2, "ms");
    row("highest position sync error RMS", "sync_position_error_rms_m", 2, "m");
    row("highest position sync error max", "sync_position_error_max_m", 2, "m");
    row("highest velocity sync error RMS", "sync_velocity_error_rms_mps", 2, "m/s");
    md << "\nVehicles at 30 Hz in every engaged second (29 or more setpoints; vehicles hit by a fault left out): "
       << worst["vehicles_at_30hz_every_second"] << " of " << worst["vehicles_judged_for_rate"] << "\n\n";
  }
  for (size_t i = 0; i < per_vehicle.size(); ++i) {
    for (const auto& f : per_vehicle[i]["faults"]) {
      md << "## Fault `" << f["step"].get<std::string>() << "` on " << per_vehicle[i]["vehicle_id"].get<std::string>()
         << " (" << f["fault"].get<std::string>() << ")\n\n| measure | value |\n|---|---|\n";
      for (const auto& [k, v] : f.items())
        if (k != "step" && k != "fault" && k != "vehicle_id") md << "| " << k << " | " << cell(v) << " |\n";
      md << "\nThe other vehicles through it:\n\n| vehicle | engaged before | breaks | setpoint rate mean / lowest s |\n"
            "|---|---|---|---|\n";
      for (const auto& o : per_vehicle)
        for (const auto& u : o["through_other_faults"])
          if (u["step"] == f["step"])
            md << "| " << o["vehicle_id"].get<std::string>() << " | " << cell(u["engaged_before"]) << " | "
               << cell(u["link_or_engagement_breaks"]) << " | " << cell(u["setpoint_rate_hz"], 2) << " / "
               << cell(u["setpoint_rate_min_1s_hz"], 0) << " |\n";
      md << "\n";
    }
  }
  if (!renderer_.is_null())
    md << "vr-renderer (" << cell(renderer_["vehicle_id"]) << "): " << renderer_["frames_saved"] << " frame(s) in "
       << renderer_["frames_dir"].get<std::string>() << "\n\n";
  md << "Plots (twin against aircraft, per vehicle): " << (run_dir_ / "report").string() << "\n\n"
     << (failures_.empty() ? "All parts ran and stopped cleanly.\n" : "Failures:\n");
  for (const auto& f : failures_) md << "- " << f << "\n";
}

}  // namespace vdt::scenario
