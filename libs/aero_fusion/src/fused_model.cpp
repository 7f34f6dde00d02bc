#include "vdt/aero_fusion/fused_model.hpp"

namespace vdt::aero_fusion {

FusedModel::FusedModel(aero::TableId table, surrogate::Ehk ehk, std::vector<std::string> low_names)
    : table_(table), ehk_(std::move(ehk)), low_names_(std::move(low_names)) {}

FusedModel::FusedModel(aero::TableId table, surrogate::Kriging kriging) : table_(table), kriging_(std::move(kriging)) {}

int FusedModel::dimension() const { return ehk_ ? ehk_->dimension() : kriging_->dimension(); }

surrogate::Prediction FusedModel::predict(const Eigen::VectorXd& x) const {
  return ehk_ ? ehk_->predict_with_mse(x) : kriging_->predict_with_mse(x);
}

surrogate::LooResult FusedModel::leave_one_out() const {
  return ehk_ ? ehk_->leave_one_out() : kriging_->leave_one_out();
}

double FusedModel::process_variance() const { return ehk_ ? ehk_->process_variance() : kriging_->process_variance(); }

Eigen::VectorXd FusedModel::theta() const { return ehk_ ? ehk_->theta() : kriging_->theta(); }

const surrogate::Diagnostics& FusedModel::diagnostics() const {
  return ehk_ ? ehk_->diagnostics() : kriging_->diagnostics();
}

double FusedModel::log_likelihood() const { return diagnostics().log_likelihood; }

}  // namespace vdt::aero_fusion
