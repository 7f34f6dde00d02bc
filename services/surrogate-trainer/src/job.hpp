// One training job: spec in, AeroDB, report and CFD advice out, progress reported as it goes.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <utility>
#include <vector>
#include <string>

#include "vdt/aero_fusion/trainer.hpp"

namespace vdt::surrogate_trainer {

struct JobOutcome {
  std::filesystem::path database, report, advice;  // advice empty when the spec asks for none
  std::string checksum;
  double seconds = 0.0;
  std::string summary;  // the report's table
};

// What the command line may change in a spec without editing it (the refinement loop trains one spec with
// different held-out cases into different folders). Empty or unset fields keep the spec's own.
struct JobOverrides {
  std::filesystem::path base, output, report_dir;
  std::optional<std::vector<std::pair<double, double>>> holdout_rad;  // (alpha, beta)
};

// "ALPHA_DEG:BETA_DEG" per item, or the single item "none"; throws std::invalid_argument naming the bad item.
std::vector<std::pair<double, double>> parse_holdout(const std::vector<std::string>& items);

JobOutcome run_job(const std::filesystem::path& spec_file, const JobOverrides& overrides, const std::string& command,
                   const aero_fusion::ProgressSink& progress);

// A progress bar on a terminal, one line per tenth otherwise (a log file).
class TerminalProgress {
 public:
  explicit TerminalProgress(bool terminal) : terminal_(terminal) {}
  void show(const aero_fusion::Progress& p);
  void finish();

 private:
  bool terminal_;
  int last_tenth_ = -1;
};

}  // namespace vdt::surrogate_trainer
