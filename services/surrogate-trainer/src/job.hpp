// One training job: spec in, AeroDB, report and CFD advice out, progress reported as it goes.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "vdt/aero_fusion/trainer.hpp"

namespace vdt::surrogate_trainer {

struct JobOutcome {
  std::filesystem::path database, report, advice;  // advice empty when the spec asks for none
  std::string checksum;
  double seconds = 0.0;
  std::string summary;  // the report's table
};

// `base`, when not empty, replaces the spec's base database.
JobOutcome run_job(const std::filesystem::path& spec_file, const std::filesystem::path& base, const std::string& command,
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
