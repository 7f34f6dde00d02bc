// Where the next CFD samples should go: the sites of the fusion domain where the fused base tables are least
// certain. Score of a site: the sum over the fused base coefficients of MSE / prior variance. A batch of k is
// chosen greedily, each pick added to the HF data at its predicted value with the hyperparameters kept
// ("kriging believer"), so that the next pick goes where the uncertainty is still high, not beside the first.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vdt/aero_fusion/spec.hpp"
#include "vdt/aero_fusion/trainer.hpp"

namespace vdt::aero_fusion {

struct AdvisedCase {
  double alpha_rad = 0.0, beta_rad = 0.0;
  double score = 0.0;  // normalised MSE summed over coefficients, before this pick
  std::string case_id;
  std::string command;
};

std::vector<AdvisedCase> advise(const TrainingSpec& spec, const TrainingResult& result);

// A ready-to-run list for the CFD case generator (format "vdt-cfd-advice"; libs/cfd/tools/run-advised.sh).
void write_advice(const std::filesystem::path& file, const TrainingSpec& spec, const std::vector<AdvisedCase>& cases);

}  // namespace vdt::aero_fusion
