#include "vdt/aero_fusion/advice.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include <algorithm>

namespace vdt::aero_fusion {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string case_id(const std::string& level, double alpha_deg, double beta_deg, double speed) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "kp2-%s-a%+.2f-b%+.2f-v%.1f", level.c_str(), alpha_deg, beta_deg, speed);
  return buf;
}

struct Refittable {
  aero::Coefficient coefficient;
  surrogate::Dataset hf;
  std::vector<surrogate::Kriging> lf;
  surrogate::KrigingOptions options;
  std::optional<FusedModel> model;
};

}  // namespace

std::vector<AdvisedCase> advise(const TrainingSpec& spec, const TrainingResult& result) {
  std::vector<AdvisedCase> picks;
  if (spec.advice.count <= 0) return picks;
  const GroupSpec* base_group = nullptr;
  for (const auto& g : spec.groups)
    if (g.term == aero::Term::kBase) base_group = &g;
  if (!base_group) throw std::runtime_error(spec.source.string() + ": advice needs a group for the base term (term 0)");
  const LoadedDataset* hf_set = nullptr;
  for (const auto& d : result.datasets)
    if (d.spec.name == base_group->high) hf_set = &d;

  std::vector<Refittable> models;
  for (const auto& m : result.models) {
    if (m.table().term != aero::Term::kBase) continue;
    Refittable r{m.table().coefficient, extract(*hf_set, aero::Term::kBase, m.table().coefficient, {spec.holdout, false}),
                 {}, {}, m};
    r.options.correlation = spec.kernel;
    r.options.nugget = spec.nugget;
    r.options.threads = 1;
    r.options.input_lower = Eigen::Vector2d(spec.domain.alpha_min_rad, 0.0);
    r.options.input_upper = Eigen::Vector2d(spec.domain.alpha_max_rad, spec.domain.beta_max_rad);
    r.options.fixed_theta = m.theta();
    if (m.is_ehk())
      for (const auto& l : m.low_names()) r.lf.push_back(result.low_models.at(l + ":" + aero::table_name(m.table())));
    models.push_back(std::move(r));
  }

  // Candidates: a Latin hypercube over the domain, alpha by beta >= 0.
  std::mt19937_64 rng(spec.advice.seed);
  const int n = spec.advice.candidates;
  std::vector<int> perm_a(n), perm_b(n);
  for (int i = 0; i < n; ++i) perm_a[i] = perm_b[i] = i;
  std::shuffle(perm_a.begin(), perm_a.end(), rng);
  std::shuffle(perm_b.begin(), perm_b.end(), rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector2d> candidates;
  for (int i = 0; i < n; ++i) {
    const double a = spec.domain.alpha_min_rad + (perm_a[i] + u(rng)) / n * (spec.domain.alpha_max_rad - spec.domain.alpha_min_rad);
    const double b = (perm_b[i] + u(rng)) / n * spec.domain.beta_max_rad;
    // Rounded to the 0.01 deg of a case id, so the advised case is the one scored.
    candidates.emplace_back(std::round(a * kDeg * 100) / 100 / kDeg, std::round(b * kDeg * 100) / 100 / kDeg);
  }

  for (int k = 0; k < spec.advice.count; ++k) {
    double best = -1.0;
    std::size_t best_i = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      double score = 0.0;
      for (const auto& m : models) {
        const double prior = m.model->process_variance();
        if (prior > 0) score += m.model->predict(candidates[i]).mse / prior;
      }
      if (score > best) {
        best = score;
        best_i = i;
      }
    }
    const Eigen::Vector2d x = candidates[best_i];
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(best_i));
    AdvisedCase c;
    c.alpha_rad = x[0];
    c.beta_rad = x[1];
    c.score = best;
    c.case_id = case_id(spec.advice.mesh_level, x[0] * kDeg, x[1] * kDeg, spec.advice.speed_mps);
    char cmd[320];
    std::snprintf(cmd, sizeof cmd, "build/bin/kp2-cfd case --level %s --alpha %.2f --beta %.2f --speed %.1f --out data/aero/cfd/cases/%s.json",
                  spec.advice.mesh_level.c_str(), x[0] * kDeg, x[1] * kDeg, spec.advice.speed_mps, c.case_id.c_str());
    c.command = cmd;
    picks.push_back(c);
    if (k + 1 == spec.advice.count) break;
    // Kriging believer: the pick joins the HF data at its predicted value, hyperparameters kept.
    for (auto& m : models) {
      const double value = m.model->predict(x).value;
      const Eigen::Index rows = m.hf.X.rows();
      m.hf.X.conservativeResize(rows + 1, Eigen::NoChange);
      m.hf.X.row(rows) = x.transpose();
      m.hf.y.conservativeResize(rows + 1);
      m.hf.y[rows] = value;
      const aero::TableId id{m.coefficient, aero::Term::kBase};
      if (m.lf.empty()) {
        m.model.emplace(id, surrogate::Kriging::fit(m.hf.X, m.hf.y, m.options));
      } else {
        auto names = m.model->low_names();  // emplace ends the old model first
        m.model.emplace(id, surrogate::Ehk::fit(m.hf, m.lf, m.options), std::move(names));
      }
    }
  }
  return picks;
}

void write_advice(const std::filesystem::path& file, const TrainingSpec& spec, const std::vector<AdvisedCase>& cases) {
  nlohmann::ordered_json j;
  j["format"] = "vdt-cfd-advice";
  j["spec"] = {{"file", spec.source.string()}, {"sha256", spec.sha256}};
  j["criterion"] = "maximum of the summed MSE / prior variance of the fused base coefficients over " +
                   std::to_string(spec.advice.candidates) + " Latin hypercube candidates (seed " +
                   std::to_string(spec.advice.seed) + "), batch by kriging believer";
  j["level"] = spec.advice.mesh_level;
  j["speed_mps"] = spec.advice.speed_mps;
  auto arr = nlohmann::ordered_json::array();
  for (const auto& c : cases)
    arr.push_back({{"case_id", c.case_id}, {"alpha_deg", std::round(c.alpha_rad * kDeg * 100) / 100},
                   {"beta_deg", std::round(c.beta_rad * kDeg * 100) / 100}, {"score", c.score}, {"command", c.command}});
  j["cases"] = arr;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error(file.string() + ": cannot write the CFD advice");
}

}  // namespace vdt::aero_fusion
