// The training samples of one AeroDB table from one dataset. Base tables are functions of (alpha, |beta|):
// the KP-2 is symmetric, so a sample at negative beta counts as its mirror image (CL, CD, Cm even in beta;
// CY, Cl, Cn odd). Rate and control terms are functions of alpha alone, taken from each dataset's probes:
// a site with one rate or one deflection set, beside the site at the same alpha with everything else zero,
// gives the derivative (C_probe - C_base) / input.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "vdt/aero/schema.hpp"
#include "vdt/aero_data/dataset.hpp"
#include "vdt/aero_fusion/spec.hpp"
#include "vdt/surrogate/ehk.hpp"

namespace vdt::aero_fusion {

int input_dimension(aero::Term term) noexcept;  // 2 for the base term, 1 for rate and control terms
bool is_odd_in_beta(aero::Coefficient c) noexcept;

// The dataset file read and moved onto the base database's reference geometry when it differs.
struct LoadedDataset {
  DatasetSpec spec;
  aero_data::Dataset data;
  std::string sha256;  // of the file's bytes
};
LoadedDataset load_dataset(const DatasetSpec& spec, const aero::ReferenceGeometry& reference);

struct ExtractOptions {
  std::vector<std::pair<double, double>> holdout;  // (alpha, |beta|) sites to leave out, radians
  bool holdout_only = false;                       // return only the held-out samples instead
};

// X is n x input_dimension(term), y the coefficient (base) or its derivative per unit input (rate, control).
// Excluded qualities are dropped; max_samples applies to the base term. Throws std::runtime_error naming the
// dataset when nothing is left.
surrogate::Dataset extract(const LoadedDataset& dataset, aero::Term term, aero::Coefficient coefficient,
                           const ExtractOptions& options = {});

}  // namespace vdt::aero_fusion
