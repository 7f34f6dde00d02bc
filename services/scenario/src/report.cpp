// The run's report: `vdt report` on the recording (plots of twin against aircraft) and the summary of what was
// measured on the bus and at the link, with every failure named.
#include <fstream>

#include "runner.hpp"
#include "text.hpp"

namespace vdt::scenario {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// What the recorder kept, from the summary metadata it wrote into its MCAP (as `vdt report` gives it): samples
// written, lost (gaps in the writers' sequence numbers) and overflowed, in all and for the loop's streams, and
// whether it stopped cleanly. Null when the report cannot be read.
nlohmann::json recorder_kept(const fs::path& report_summary) {
  std::ifstream in(report_summary);
  const auto r = nlohmann::json::parse(in, nullptr, false);
  if (!r.is_object() || !r.contains("metadata") || !r["metadata"].contains("vdt.recorder.summary")) return nullptr;
  const auto& m = r["metadata"]["vdt.recorder.summary"];
  const auto count = [&m](const std::string& key) -> nlohmann::json {
    if (!m.contains(key) || !m[key].is_string()) return nullptr;
    try {
      return std::stoll(m[key].get<std::string>());
    } catch (const std::exception&) {
      return nullptr;
    }
  };
  nlohmann::json k;
  k["clean_stop"] = r.value("clean_stop", false);
  for (const char* what : {"written", "lost", "overflow", "rejected"}) k[std::string("total_") + what] = count(std::string("total.") + what);
  for (const char* topic : {"vdt/twin/vehicle_state", "vdt/physical/vehicle_state", "vdt/d2p/control_setpoint"})
    k["topics"][topic] = {{"written", count(std::string("topic.") + topic + ".written")},
                          {"lost", count(std::string("topic.") + topic + ".lost")}};
  return k;
}

}  // namespace

void Runner::write_report(const nlohmann::json& measured) {
  nlohmann::json j;
  j["vehicle_id"] = cfg_.vehicle_id;
  j["run_dir"] = run_dir_.string();
  j["measured"] = measured;
  j["faults"] = faults_;
  if (cfg_.vr_renderer_config) {
    int frames = 0;
    if (fs::exists(run_dir_ / "frames"))
      for (const auto& e : fs::directory_iterator(run_dir_ / "frames"))
        if (e.path().extension() == ".jpg" || e.path().extension() == ".jpeg") ++frames;
    j["vr_renderer"] = {{"frames_dir", (run_dir_ / "frames").string()}, {"frames_saved", frames}};
    if (frames == 0) failures_.push_back("the vr-renderer saved no frame in " + (run_dir_ / "frames").string());
  }
  fs::path recording;
  if (fs::exists(run_dir_ / "recording"))
    for (const auto& e : fs::directory_iterator(run_dir_ / "recording"))
      if (e.path().extension() == ".mcap") recording = e.path();
  if (recording.empty()) {
    failures_.push_back("no recording in " + (run_dir_ / "recording").string());
  } else {
    j["recording"] = recording.string();
    Child report("vdt report", bin_dir_ / "vdt", {"report", recording.string(), "--out", (run_dir_ / "report").string()},
                 run_dir_ / "vdt-report.log");
    const auto end = Clock::now() + 120s;
    while (report.running() && Clock::now() < end) std::this_thread::sleep_for(50ms);
    const auto rc = report.running() ? std::nullopt : report.exit_code();
    if (rc != 0) failures_.push_back("vdt report failed (log " + (run_dir_ / "vdt-report.log").string() + ")");
    j["plots"] = (run_dir_ / "report").string();
    j["recorder"] = rc == 0 ? recorder_kept(run_dir_ / "report" / "summary.json") : nlohmann::json();
  }
  j["failures"] = failures_;
  j["passed"] = failures_.empty();
  std::ofstream(run_dir_ / "scenario_summary.json") << j.dump(2) << "\n";

  std::ofstream md(run_dir_ / "scenario_summary.md");
  const auto& m = measured;
  const auto& lat = m["twin_to_setpoint_latency_ms"];
  md << "# Tele-operation scenario: " << cfg_.vehicle_id << "\n\n"
     << "| measure | value |\n|---|---|\n"
     << "| engaged | " << shown(m["engaged_window_s"], 1) << " s in " << shown(m["engaged_windows"]) << " window(s) |\n"
     << "| setpoints | " << shown(m["setpoints"]) << " |\n"
     << "| setpoint rate (mean / lowest second / highest second) | " << shown(m["setpoint_rate_hz"], 2) << " / "
     << shown(m["setpoint_rate_min_1s_hz"], 0) << " / " << shown(m["setpoint_rate_max_1s_hz"], 0) << " Hz |\n"
     << "| twin stamp -> setpoint latency p50 / p95 / p99 / max | " << shown(lat["p50"], 2) << " / "
     << shown(lat["p95"], 2) << " / " << shown(lat["p99"], 2) << " / " << shown(lat["max"], 2) << " ms |\n"
     << "| position sync error RMS / max | " << shown(m["sync_position_error_m"]["rms"], 2) << " / "
     << shown(m["sync_position_error_m"]["max"], 2) << " m |\n"
     << "| velocity sync error RMS / max | " << shown(m["sync_velocity_error_mps"]["rms"], 2) << " / "
     << shown(m["sync_velocity_error_mps"]["max"], 2) << " m/s |\n"
     << "| aircraft response lag behind the twin (best velocity alignment) | "
     << shown(m["aircraft_response_lag_s"], 2) << " s, velocity error RMS there "
     << shown(m["sync_velocity_error_at_lag_mps"], 2) << " m/s |\n"
     << "| aligned samples | " << shown(m["sync_samples"]) << " |\n";
  if (j.contains("recorder") && j["recorder"].is_object()) {
    const auto& k = j["recorder"];
    md << "| recorder: written / lost / overflow (all topics) | " << shown(k["total_written"]) << " / "
       << shown(k["total_lost"]) << " / " << shown(k["total_overflow"]) << (k["clean_stop"].get<bool>() ? ", clean stop" : ", NOT a clean stop")
       << " |\n";
    for (const auto& [topic, c] : k["topics"].items())
      md << "| recorder: " << topic << " written / lost | " << shown(c["written"]) << " / " << shown(c["lost"]) << " |\n";
  }
  md << "\n";
  for (const auto& f : faults_) {
    md << "## Fault `" << f["step"].get<std::string>() << "` (" << f["fault"].get<std::string>() << ")\n\n"
       << "| measure | value |\n|---|---|\n";
    for (const auto& [k, v] : f.items())
      if (k != "step" && k != "fault") md << "| " << k << " | " << shown(v) << " |\n";
    md << "\n";
  }
  if (j.contains("vr_renderer"))
    md << "vr-renderer: " << j["vr_renderer"]["frames_saved"] << " frame(s) in "
       << j["vr_renderer"]["frames_dir"].get<std::string>() << "\n\n";
  md << "Plots (twin against aircraft): " << (run_dir_ / "report").string() << "\n\n"
     << (failures_.empty() ? "All parts ran and stopped cleanly.\n" : "Failures:\n");
  for (const auto& f : failures_) md << "- " << f << "\n";
}

}  // namespace vdt::scenario
