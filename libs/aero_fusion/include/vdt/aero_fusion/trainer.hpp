// Trains an AeroDB from a spec: loads the datasets, fits every LF kriging model and then one fused model per
// table (EHK, or kriging on one source), in parallel, and writes the fused values, with their kriging MSE as
// the per-point variance, into the tables of the base database (assemble.hpp).
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "vdt/aero/aerodb.hpp"
#include "vdt/aero_fusion/fused_model.hpp"
#include "vdt/aero_fusion/spec.hpp"
#include "vdt/aero_fusion/training_data.hpp"

namespace vdt::aero_fusion {

enum class Stage { kLoading, kFittingLow, kFittingHigh, kValidating, kWriting, kDone, kFailed };
std::string_view name(Stage s) noexcept;

struct Progress {
  Stage stage = Stage::kLoading;
  std::string table;            // the model just finished, e.g. "CL_0" or "vlm:CL_0"
  double fraction = 0.0;        // of the whole job, 0..1
  double log_likelihood = 0.0;  // of that model
  double eta_s = -1.0;          // negative while unknown
  std::string detail;
};
// Called from the worker threads, one call at a time.
using ProgressSink = std::function<void(const Progress&)>;

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

struct SourceError {
  std::string source;
  double rmse = kNotMeasured;
  int samples = 0;
};

// One held-out HF sample: where it is, its value, and what the fused model and the HF source alone predict there.
struct HeldOutPoint {
  std::vector<double> x;  // the table's coordinates (alpha, |beta| in rad for base terms)
  double hf = 0.0;
  double fused = 0.0;
  double high_only = kNotMeasured;  // EHK only
};

// What the report says about one table.
struct TableReport {
  aero::TableId table{};
  std::string high;
  std::vector<std::string> low;
  int high_samples = 0;
  std::vector<int> low_samples;
  double loo_rmse = kNotMeasured;          // the fused model, leave-one-out on the HF samples
  double high_only_loo_rmse = kNotMeasured;  // kriging on the HF samples alone (EHK only)
  std::vector<SourceError> low_at_high;    // each LF model against the HF samples
  std::vector<double> rho;                 // per LF source (0: dropped as redundant)
  double process_variance = 0.0;
  double log_likelihood = 0.0;
  int holdout_samples = 0;
  double holdout_rmse = kNotMeasured, holdout_high_only_rmse = kNotMeasured;
  std::vector<SourceError> holdout_low;
  std::vector<HeldOutPoint> holdout_points;
  double fit_seconds = 0.0;
  std::vector<std::string> warnings;
};

struct TrainingResult {
  aero::AeroDb db;
  std::vector<FusedModel> models;        // one per fitted table, in spec order
  std::vector<TableReport> tables;       // same order
  std::vector<LoadedDataset> datasets;   // spec order
  std::map<std::string, surrogate::Kriging> low_models;  // "<dataset>:<table>"
  double seconds = 0.0, low_seconds = 0.0, high_seconds = 0.0;
  unsigned threads = 1;
};

TrainingResult train(const TrainingSpec& spec, const ProgressSink& progress = {});

}  // namespace vdt::aero_fusion
