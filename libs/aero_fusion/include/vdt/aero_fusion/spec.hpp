// A training spec: which datasets feed which AeroDB tables at which fidelity, where the fused values replace
// the base database, and how the kriging models are fitted (docs/SURROGATE_TRAINER.md). Read from YAML with
// every error naming the file, line, key and reason.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "vdt/aero/schema.hpp"
#include "vdt/aero_data/dataset.hpp"
#include "vdt/surrogate/options.hpp"

namespace vdt::aero_fusion {

struct DatasetSpec {
  std::string name;                            // how the spec and the report refer to it
  std::filesystem::path file;                  // a vdt-aero-dataset file
  std::vector<aero_data::Quality> exclude;     // samples of these qualities are not used
  int max_samples = 0;                         // > 0: a space-filling subset of the base samples (LF sources)
};

// How a table group is fused. kEhk: one HF source and one or more LF sources. kKriging: the `high` source
// alone (the single-source databases of the mission comparison, and the CFD-only baseline).
enum class Method : std::uint8_t { kEhk, kKriging };

// One term of the buildup for some coefficients, from one HF and several LF sources.
struct GroupSpec {
  aero::Term term = aero::Term::kBase;
  std::vector<aero::Coefficient> coefficients;
  std::string high;               // dataset name
  std::vector<std::string> low;   // dataset names (kEhk)
};

// A box in (alpha, |beta|) where fused values replace the base database, with a band outside it over which
// they blend into the base linearly (so the tables have no step at the edge).
struct FusionDomain {
  double alpha_min_rad = 0.0, alpha_max_rad = 0.0;
  double beta_max_rad = 0.0;   // |beta|: the KP-2 is symmetric, so beta >= 0 data cover both signs
  double blend_rad = 0.0;
};

struct AdviceSpec {
  int count = 0;          // how many CFD cases to advise (0: none)
  int candidates = 400;   // Latin hypercube candidates in the domain
  std::uint64_t seed = 1;
  double speed_mps = 25.0;
  std::string mesh_level = "medium";
};

struct TrainingSpec {
  std::filesystem::path source;   // the spec file
  std::string sha256;             // of the spec file's bytes
  std::string database_id;
  std::string database_version;
  std::filesystem::path base;     // the AeroDB the fused tables are written into (breakpoints, other tables)
  std::filesystem::path output;   // the AeroDB written
  std::filesystem::path report_dir;
  Method method = Method::kEhk;
  // kAll: every LF source of a group. kLeaveOneOut: per table, the subset of the group's LF sources whose EHK has
  // the smallest leave-one-out error on the HF samples (with fewer sources than HF samples minus one), because
  // m sources need well over m HF samples: with few, a spurious source only adds freedom (docs/SURROGATE_TRAINER.md).
  enum class LowSelection : std::uint8_t { kAll, kLeaveOneOut } low_selection = LowSelection::kAll;
  std::vector<DatasetSpec> datasets;
  std::vector<GroupSpec> groups;
  FusionDomain domain;
  std::vector<std::pair<double, double>> holdout;  // (alpha, beta) rad of HF samples kept out of training
  surrogate::Correlation kernel = surrogate::Correlation::gaussian;
  double theta_lower = 1e-3, theta_upper = 1e2;
  int starts = 4;
  unsigned threads = 0;           // parallel fits; 0: the hardware's
  double nugget = 1e-10;
  bool estimate_nugget = false;   // by maximum likelihood with theta: for noisy sources (finite-difference probes)
  AdviceSpec advice;

  const DatasetSpec& dataset(const std::string& name) const;  // throws std::out_of_range naming it
};

// Loads and validates; throws vdt::config::ConfigError (file, line, key, reason).
TrainingSpec load_spec(const std::filesystem::path& file);
TrainingSpec parse_spec(const std::string& yaml_text, const std::filesystem::path& source_name);

}  // namespace vdt::aero_fusion
