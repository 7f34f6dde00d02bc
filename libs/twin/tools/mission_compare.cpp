// kp2-mission-compare: flies the seed's mission (take-off and climb, cruise, descent, landing; libs/twin's
// fly_mission) in lockstep on each AeroDB given, with the same autopilot and gains, and writes the seed's
// figure (altitude, pitch angle and aerodynamic pitching moment against time for all of them), the samples as
// CSV, and a table of where each run diverges from the reference run.
//   kp2-mission-compare --aerodb ehk=data/aerodb/kp2-ehk.json --aerodb handbook=build/data/kp2_aerodb.json ...
//                       [--reference ehk] [--gains config/control/kp2_gains.yaml] --out DIR
#include <CLI/CLI.hpp>

#include <atomic>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>
#include <thread>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/control/gains.hpp"
#include "vdt/plot/plot.hpp"
#include "vdt/twin/mission.hpp"

namespace {
namespace tw = vdt::twin;
constexpr double kDeg = 180.0 / std::numbers::pi;

// The sample of run r nearest to time t (samples are on a fixed period from 0).
const tw::MissionSample* at_time(const tw::MissionResult& r, double t) {
  if (r.samples.empty()) return nullptr;
  const double period = r.samples.size() > 1 ? r.samples[1].t_s - r.samples[0].t_s : 0.1;
  const auto i = static_cast<std::size_t>(std::lround((t - r.samples[0].t_s) / period));
  return i < r.samples.size() ? &r.samples[i] : nullptr;
}

std::string fixed(double v, int digits = 1) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"kp2-mission-compare: the seed's mission on each AeroDB, same autopilot and gains"};
  std::vector<std::string> aerodbs;
  std::string reference, gains_file = "config/control/kp2_gains.yaml", out_dir;
  cli.add_option("--aerodb", aerodbs, "LABEL=FILE, one per database (repeat)")->required();
  cli.add_option("--reference", reference, "the label the others are compared with (default: the first)");
  cli.add_option("--gains", gains_file, "the autopilot gains")->capture_default_str();
  cli.add_option("--out", out_dir, "output folder")->required();
  CLI11_PARSE(cli, argc, argv);
  try {
    std::vector<std::pair<std::string, std::shared_ptr<const vdt::aero::AeroDb>>> dbs;
    for (const auto& a : aerodbs) {
      const auto eq = a.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
        throw std::invalid_argument("--aerodb '" + a + "': expected LABEL=FILE");
      dbs.emplace_back(a.substr(0, eq), std::make_shared<const vdt::aero::AeroDb>(vdt::aero::read_aerodb(a.substr(eq + 1))));
    }
    if (reference.empty()) reference = dbs.front().first;
    const auto gains = vdt::control::load_control_gains_file(gains_file);
    std::vector<tw::MissionResult> runs(dbs.size());
    {
      std::vector<std::jthread> pool;
      std::atomic<std::size_t> next{0};
      const unsigned threads = std::max(1u, std::min<unsigned>(std::thread::hardware_concurrency(), static_cast<unsigned>(dbs.size())));
      for (unsigned t = 0; t < threads; ++t)
        pool.emplace_back([&] {
          for (std::size_t i = next++; i < dbs.size(); i = next++) runs[i] = tw::fly_mission(dbs[i].second, dbs[i].first, gains);
        });
    }
    const tw::MissionResult* ref = nullptr;
    for (const auto& r : runs)
      if (r.label == reference) ref = &r;
    if (!ref) throw std::invalid_argument("--reference '" + reference + "' is not one of the --aerodb labels");

    std::filesystem::create_directories(out_dir);
    std::vector<vdt::plot::Chart> charts;
    struct Panel {
      std::string title, unit;
      double (*value)(const tw::MissionSample&);
    };
    const Panel panels[] = {
        {"altitude", "altitude (m)", [](const tw::MissionSample& s) { return s.altitude_m; }},
        {"pitch angle", "pitch (deg)", [](const tw::MissionSample& s) { return s.pitch_rad * kDeg; }},
        {"aerodynamic pitching moment about the CG", "M_y aero (N m)", [](const tw::MissionSample& s) { return s.aero_pitch_moment_nm; }}};
    for (const auto& p : panels) {
      vdt::plot::Chart chart({"The seed's mission on each AeroDB: " + p.title, {"time (s)", std::nullopt, std::nullopt},
                              {p.unit, std::nullopt, std::nullopt}, 1200, 360});
      for (std::size_t i = 0; i < runs.size(); ++i) {
        vdt::plot::Series s{runs[i].label, {}, {}, vdt::plot::palette(i), runs[i].label == reference ? 3 : 2};
        for (const auto& m : runs[i].samples) {
          s.x.push_back(m.t_s);
          s.y.push_back(p.value(m));
        }
        chart.add(std::move(s));
      }
      charts.push_back(std::move(chart));
    }
    vdt::plot::save_stacked_png(charts, std::filesystem::path(out_dir) / "mission_comparison.png");

    std::ofstream csv(std::filesystem::path(out_dir) / "mission_comparison.csv");
    csv << "aerodb,t_s,phase,altitude_m,pitch_deg,airspeed_mps,aero_pitch_moment_nm,north_m\n" << std::setprecision(9);
    for (const auto& r : runs)
      for (const auto& m : r.samples)
        csv << r.label << "," << m.t_s << "," << name(m.phase) << "," << m.altitude_m << "," << m.pitch_rad * kDeg << ","
            << m.airspeed_mps << "," << m.aero_pitch_moment_nm << "," << m.north_m << "\n";

    std::ostringstream md;
    md << "| AeroDB | database | end | phases began at (s): transition, cruise, back transition, landing, landed | "
          "max pitch in cruise (deg) | max abs aero M_y (N m) | max abs altitude difference to " << reference
       << " (m), at (s) | first time it differs by more than 2 m (s) |\n|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& r = runs[i];
      double max_pitch = -1e9, max_my = 0, max_dalt = 0, at = 0, first = -1;
      for (const auto& m : r.samples) {
        if (m.phase == tw::MissionPhase::kCruise) max_pitch = std::max(max_pitch, m.pitch_rad * kDeg);
        max_my = std::max(max_my, std::abs(m.aero_pitch_moment_nm));
        if (const auto* o = at_time(*ref, m.t_s)) {
          const double d = std::abs(m.altitude_m - o->altitude_m);
          if (d > max_dalt) {
            max_dalt = d;
            at = m.t_s;
          }
          if (first < 0 && d > 2.0) first = m.t_s;
        }
      }
      std::string phases;
      for (std::size_t k = 1; k < r.phase_start_s.size(); ++k) phases += (k > 1 ? ", " : "") + fixed(r.phase_start_s[k]);
      md << "| " << r.label << " | " << dbs[i].second->info().id << "@" << dbs[i].second->info().version << " | "
         << (r.end == tw::MissionPhase::kLanded ? "landed" : "failed: " + r.failure) << " | " << phases << " | "
         << (max_pitch > -1e8 ? fixed(max_pitch) : "-") << " | " << fixed(max_my, 2) << " | "
         << (&r == ref ? "-" : fixed(max_dalt) + " at " + fixed(at)) << " | "
         << (&r == ref ? "-" : first < 0 ? "never" : fixed(first)) << " |\n";
    }
    std::ofstream(std::filesystem::path(out_dir) / "mission_comparison.md") << md.str();
    std::cout << md.str() << "\nwrote " << out_dir << "/mission_comparison.png, .csv, .md\n";
    bool all_landed = true;
    for (const auto& r : runs) all_landed = all_landed && r.end == tw::MissionPhase::kLanded;
    return all_landed ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "kp2-mission-compare: " << e.what() << "\n";
    return 1;
  }
}
