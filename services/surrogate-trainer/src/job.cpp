#include "job.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero_fusion/advice.hpp"
#include "vdt/aero_fusion/report.hpp"

namespace vdt::surrogate_trainer {

std::vector<std::pair<double, double>> parse_holdout(const std::vector<std::string>& items) {
  std::vector<std::pair<double, double>> out;
  if (items.size() == 1 && items[0] == "none") return out;
  constexpr double kDeg = M_PI / 180.0;
  for (const auto& item : items) {
    const auto colon = item.find(':');
    std::size_t used_a = 0, used_b = 0;
    double a = 0, b = 0;
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      a = std::stod(item.substr(0, colon), &used_a);
      b = std::stod(item.substr(colon + 1), &used_b);
    } catch (const std::exception&) {
      used_a = used_b = 0;
    }
    if (colon == std::string::npos || used_a != colon || used_b != item.size() - colon - 1 || !std::isfinite(a) ||
        !std::isfinite(b))
      throw std::invalid_argument("--holdout '" + item + "': expected ALPHA_DEG:BETA_DEG, e.g. 14.88:6.08");
    out.emplace_back(a * kDeg, b * kDeg);
  }
  return out;
}

JobOutcome run_job(const std::filesystem::path& spec_file, const JobOverrides& overrides, const std::string& command,
                   const aero_fusion::ProgressSink& progress) {
  auto spec = aero_fusion::load_spec(spec_file);
  if (!overrides.base.empty()) spec.base = overrides.base;
  if (!overrides.output.empty()) spec.output = overrides.output;
  if (!overrides.report_dir.empty()) spec.report_dir = overrides.report_dir;
  if (overrides.holdout_rad) spec.holdout = *overrides.holdout_rad;
  auto result = aero_fusion::train(spec, progress);
  if (progress) progress({aero_fusion::Stage::kValidating, "", 0.97, 0.0, -1.0, "writing the report"});
  JobOutcome out;
  const auto files = aero_fusion::write_report(spec, result, command);
  out.report = files.markdown;
  if (spec.advice.count > 0) {
    if (progress) progress({aero_fusion::Stage::kValidating, "", 0.98, 0.0, -1.0, "advising the next CFD cases"});
    out.advice = spec.report_dir / "cfd_advice.json";
    aero_fusion::write_advice(out.advice, spec, aero_fusion::advise(spec, result));
  }
  if (progress) progress({aero_fusion::Stage::kWriting, "", 0.99, 0.0, -1.0, "writing " + spec.output.string()});
  if (spec.output.has_parent_path()) std::filesystem::create_directories(spec.output.parent_path());
  // Read back what was written: the file on disk, not the memory, is what a twin will fly on.
  aero::write_aerodb(result.db, spec.output);
  out.checksum = aero::content_checksum(aero::read_aerodb(spec.output));
  out.database = spec.output;
  out.seconds = result.seconds;
  out.summary = aero_fusion::summary_table(result);
  return out;
}

void TerminalProgress::show(const aero_fusion::Progress& p) {
  const int percent = static_cast<int>(std::lround(100.0 * p.fraction));
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = percent * kWidth / 100;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '-');
    char eta[32] = "";
    if (p.eta_s >= 0) std::snprintf(eta, sizeof eta, " ETA %4.0f s", p.eta_s);
    std::fprintf(stderr, "\r[%s] %3d%% %-22s %-28.28s%s", bar.c_str(), percent, std::string(name(p.stage)).c_str(),
                 p.table.c_str(), eta);
    std::fflush(stderr);
    return;
  }
  const int tenth = percent / 10;
  if (tenth == last_tenth_) return;
  last_tenth_ = tenth;
  std::fprintf(stderr, "surrogate-trainer: %3d%% %s %s%s\n", percent, std::string(name(p.stage)).c_str(),
               p.table.c_str(), p.eta_s >= 0 ? (" ETA " + std::to_string(static_cast<int>(p.eta_s)) + " s").c_str() : "");
}

void TerminalProgress::finish() {
  if (terminal_) std::fprintf(stderr, "\n");
}

}  // namespace vdt::surrogate_trainer
