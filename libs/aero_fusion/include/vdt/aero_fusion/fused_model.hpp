// The fitted model of one AeroDB table: EHK on one HF and several LF sources, or kriging on one source.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vdt/aero/schema.hpp"
#include "vdt/surrogate/ehk.hpp"
#include "vdt/surrogate/kriging.hpp"

namespace vdt::aero_fusion {

class FusedModel {
 public:
  FusedModel(aero::TableId table, surrogate::Ehk ehk, std::vector<std::string> low_names);
  FusedModel(aero::TableId table, surrogate::Kriging kriging);

  aero::TableId table() const noexcept { return table_; }
  int dimension() const;
  surrogate::Prediction predict(const Eigen::VectorXd& x) const;
  surrogate::LooResult leave_one_out() const;
  double process_variance() const;
  Eigen::VectorXd theta() const;  // on the unit-box inputs
  double log_likelihood() const;
  const surrogate::Diagnostics& diagnostics() const;
  bool is_ehk() const noexcept { return ehk_.has_value(); }
  const surrogate::Ehk* ehk() const noexcept { return ehk_ ? &*ehk_ : nullptr; }
  const std::vector<std::string>& low_names() const noexcept { return low_names_; }

 private:
  aero::TableId table_;
  std::optional<surrogate::Ehk> ehk_;
  std::optional<surrogate::Kriging> kriging_;
  std::vector<std::string> low_names_;
};

}  // namespace vdt::aero_fusion
