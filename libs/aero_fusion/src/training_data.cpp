#include "vdt/aero_fusion/training_data.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "vdt/aero_data/io.hpp"
#include "vdt/aero_data/transform.hpp"
#include "vdt/hash/sha256.hpp"

namespace vdt::aero_fusion {
namespace {

using aero_data::Column;

Column output_column(aero::Coefficient c) { return aero_data::kOutputs[static_cast<std::size_t>(c)]; }

// The probe input a rate or control term is the derivative by.
Column probe_column(aero::Term t) {
  switch (t) {
    case aero::Term::kPitchRate: return Column::kQHat;
    case aero::Term::kRollRate: return Column::kPHat;
    case aero::Term::kYawRate: return Column::kRHat;
    case aero::Term::kElevator: return Column::kDeltaE;
    case aero::Term::kAileron: return Column::kDeltaA;
    case aero::Term::kRudder: return Column::kDeltaR;
    case aero::Term::kBase: break;
  }
  return Column::kAlpha;
}

constexpr Column kProbeInputs[] = {Column::kPHat, Column::kQHat, Column::kRHat,
                                   Column::kDeltaE, Column::kDeltaA, Column::kDeltaR};

bool excluded(const aero_data::Sample& s, const DatasetSpec& spec) {
  return std::find(spec.exclude.begin(), spec.exclude.end(), s.quality) != spec.exclude.end();
}

// The only non-zero probe input of a sample, or kAlpha when none is set.
Column active_probe(const aero_data::Sample& s) {
  Column active = Column::kAlpha;
  for (Column c : kProbeInputs)
    if (s.value_or(c, 0.0) != 0.0) active = active == Column::kAlpha ? c : Column::kNote;  // kNote: several
  return active;
}

bool near(double a, double b) { return std::abs(a - b) < 1e-9; }

bool in_holdout(double alpha, double beta, const ExtractOptions& o) {
  for (const auto& [a, b] : o.holdout)
    if (std::abs(alpha - a) < 1e-6 && std::abs(beta - b) < 1e-6) return true;
  return false;
}

}  // namespace

int input_dimension(aero::Term term) noexcept { return term == aero::Term::kBase ? 2 : 1; }

bool is_odd_in_beta(aero::Coefficient c) noexcept {
  return c == aero::Coefficient::kCY || c == aero::Coefficient::kCl || c == aero::Coefficient::kCn;
}

LoadedDataset load_dataset(const DatasetSpec& spec, const aero::ReferenceGeometry& reference) {
  std::ifstream in(spec.file, std::ios::binary);
  if (!in) throw std::runtime_error(spec.file.string() + ": cannot open dataset '" + spec.name + "'");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const std::string text = bytes.str();
  std::istringstream parse(text);
  LoadedDataset out{spec, aero_data::read_dataset(parse, spec.file.string()), hash::sha256_hex(text)};
  const auto& r = out.data.header.reference;
  const bool same = std::abs(r.area_m2 - reference.area_m2) < 1e-9 && std::abs(r.span_m - reference.span_m) < 1e-9 &&
                    std::abs(r.chord_m - reference.chord_m) < 1e-9 &&
                    (r.moment_reference_point_m - reference.moment_reference_point_m).norm() < 1e-9;
  if (!same) out.data = aero_data::change_reference(out.data, reference);
  return out;
}

surrogate::Dataset extract(const LoadedDataset& ds, aero::Term term, aero::Coefficient coefficient,
                           const ExtractOptions& options) {
  const Column out = output_column(coefficient);
  std::vector<std::vector<double>> x;
  std::vector<double> y;
  const auto& samples = ds.data.samples;
  if (term == aero::Term::kBase) {
    std::vector<std::size_t> base;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const auto& s = samples[i];
      if (excluded(s, ds.spec) || !s.get(out) || active_probe(s) != Column::kAlpha) continue;
      base.push_back(i);
    }
    if (ds.spec.max_samples > 0 && static_cast<int>(base.size()) > ds.spec.max_samples) {
      // A space-filling subset (greedy farthest point in alpha, |beta| scaled by their spans; the same on every
      // run): the O(n^3) fit of thousands of LF samples is not needed for a smooth two-dimensional trend, but
      // a random subset can leave a corner empty, where a Gaussian-correlation model then extrapolates wildly.
      auto coords = [&](std::size_t i) {
        return Eigen::Vector2d(samples[i].value_or(Column::kAlpha, 0.0) / (50.0 * std::numbers::pi / 180.0),
                               std::abs(samples[i].value_or(Column::kBeta, 0.0)) / (20.0 * std::numbers::pi / 180.0));
      };
      std::vector<std::size_t> chosen{base.front()};
      std::vector<double> distance(base.size());
      for (std::size_t k = 0; k < base.size(); ++k) distance[k] = (coords(base[k]) - coords(chosen[0])).norm();
      while (static_cast<int>(chosen.size()) < ds.spec.max_samples) {
        const auto far = static_cast<std::size_t>(std::max_element(distance.begin(), distance.end()) - distance.begin());
        chosen.push_back(base[far]);
        const Eigen::Vector2d c = coords(base[far]);
        for (std::size_t k = 0; k < base.size(); ++k) distance[k] = std::min(distance[k], (coords(base[k]) - c).norm());
      }
      std::sort(chosen.begin(), chosen.end());
      base = std::move(chosen);
    }
    for (std::size_t i : base) {
      const auto& s = samples[i];
      const double alpha = s.value_or(Column::kAlpha, 0.0);
      const double beta = s.value_or(Column::kBeta, 0.0);
      const double sign = beta < 0.0 && is_odd_in_beta(coefficient) ? -1.0 : 1.0;
      const bool held = in_holdout(alpha, std::abs(beta), options);
      if (held != options.holdout_only) continue;
      x.push_back({alpha, std::abs(beta)});
      y.push_back(sign * *s.get(out));
    }
  } else {
    const Column input = probe_column(term);
    // The zero-input sites at beta 0, by alpha.
    std::map<double, const aero_data::Sample*> zero;
    for (const auto& s : samples)
      if (!excluded(s, ds.spec) && s.get(out) && active_probe(s) == Column::kAlpha && s.value_or(Column::kBeta, 0.0) == 0.0)
        zero.emplace(s.value_or(Column::kAlpha, 0.0), &s);
    for (const auto& s : samples) {
      if (excluded(s, ds.spec) || !s.get(out) || active_probe(s) != input || s.value_or(Column::kBeta, 0.0) != 0.0) continue;
      const double alpha = s.value_or(Column::kAlpha, 0.0);
      auto it = zero.lower_bound(alpha - 1e-9);
      if (it == zero.end() || !near(it->first, alpha)) continue;
      if (in_holdout(alpha, 0.0, options) != options.holdout_only) continue;
      x.push_back({alpha});
      y.push_back((*s.get(out) - *it->second->get(out)) / *s.get(input));
    }
  }
  surrogate::Dataset d;
  d.name = ds.spec.name + ":" + aero::table_name({coefficient, term});
  if (x.empty()) {
    if (options.holdout_only) return d;
    throw std::runtime_error(ds.spec.file.string() + ": dataset '" + ds.spec.name + "' has no usable samples for " +
                             aero::table_name({coefficient, term}) +
                             (term == aero::Term::kBase ? "" : " (no probe site beside a zero-input site at the same alpha)"));
  }
  d.X.resize(static_cast<Eigen::Index>(x.size()), input_dimension(term));
  d.y.resize(static_cast<Eigen::Index>(y.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < x[i].size(); ++j) d.X(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = x[i][j];
    d.y(static_cast<Eigen::Index>(i)) = y[i];
  }
  return d;
}

}  // namespace vdt::aero_fusion
