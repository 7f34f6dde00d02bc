// The training report: per table, the leave-one-out error of the fused model and of the HF source alone, each
// LF source's error at the HF samples, rho per LF source, the held-out errors; and the seed's figure, CL and Cm
// against alpha at beta 0 from every source with the fused result and its 2-sigma band.
#pragma once

#include <filesystem>
#include <string>

#include "vdt/aero_fusion/spec.hpp"
#include "vdt/aero_fusion/trainer.hpp"

namespace vdt::aero_fusion {

struct ReportFiles {
  std::filesystem::path json, markdown, figure, figure_data;
};

// Writes report.json, report.md, seed_figure.png and seed_figure.csv into spec.report_dir.
ReportFiles write_report(const TrainingSpec& spec, const TrainingResult& result, const std::string& command);

// The markdown table of the report (also printed by the trainer).
std::string summary_table(const TrainingResult& result);

}  // namespace vdt::aero_fusion
