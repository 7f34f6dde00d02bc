#include "vdt/aero_fusion/trainer.hpp"

#include <atomic>
#include <limits>
#include <optional>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero_fusion/assemble.hpp"

namespace vdt::aero_fusion {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Runs jobs[0..n) on `threads` workers; the first exception is rethrown after all workers stop.
void run_parallel(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t i = next++; i < n && !failed; i = next++) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
  }
  if (error) std::rethrow_exception(error);
}

// Nothing to fit when every value is the same (a source that does not model an effect, e.g. no aileron side
// force in the handbook).
bool constant(const Eigen::VectorXd& y) {
  return y.size() == 0 || y.maxCoeff() - y.minCoeff() <= 1e-12 * std::max(1.0, y.cwiseAbs().maxCoeff());
}

double rmse(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == 0 ? kNotMeasured : std::sqrt((a - b).squaredNorm() / static_cast<double>(a.size()));
}

// Reports progress with an ETA from the mean time of the models finished so far.
class ProgressTracker {
 public:
  ProgressTracker(const ProgressSink& sink, std::size_t total, unsigned threads)
      : sink_(sink), total_(total), threads_(threads), start_(Clock::now()) {}
  void finished(Stage stage, const std::string& table, double log_likelihood) {
    std::lock_guard lock(mutex_);
    ++done_;
    Progress p;
    p.stage = stage;
    p.table = table;
    p.fraction = 0.05 + 0.9 * static_cast<double>(done_) / static_cast<double>(total_);
    p.log_likelihood = log_likelihood;
    const double elapsed = seconds_since(start_);
    p.eta_s = elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_);
    p.detail = std::to_string(done_) + " of " + std::to_string(total_) + " models on " + std::to_string(threads_) +
               " threads";
    if (sink_) sink_(p);
  }
  void stage(Stage stage, double fraction, const std::string& detail) {
    std::lock_guard lock(mutex_);
    if (sink_) sink_({stage, "", fraction, 0.0, -1.0, detail});
  }

 private:
  const ProgressSink& sink_;
  std::size_t total_, done_ = 0;
  unsigned threads_;
  Clock::time_point start_;
  std::mutex mutex_;
};

struct LowJob {
  std::string key;  // "<dataset>:<table>"
  std::size_t dataset;
  aero::TableId table;
};

struct HighJob {
  std::size_t group;
  aero::Coefficient coefficient;
};

double mach_of_samples(const aero_data::Dataset& d) {
  for (const auto& s : d.samples) {
    if (auto m = s.get(aero_data::Column::kMach); m && *m > 0) return *m;
    if (auto v = s.get(aero_data::Column::kSpeed); v && *v > 0) return *v / 340.294;  // ISA sea level
  }
  return 0.0;
}

double probe_deflection(const aero_data::Dataset& d, aero::Term term) {
  const auto column = term == aero::Term::kElevator  ? aero_data::Column::kDeltaE
                      : term == aero::Term::kAileron ? aero_data::Column::kDeltaA
                                                     : aero_data::Column::kDeltaR;
  for (const auto& s : d.samples)
    if (auto v = s.get(column); v && *v != 0.0) return *v;
  return 0.0;
}

}  // namespace

std::string_view name(Stage s) noexcept {
  switch (s) {
    case Stage::kLoading: return "loading";
    case Stage::kFittingLow: return "fitting_low_fidelity";
    case Stage::kFittingHigh: return "fitting_high_fidelity";
    case Stage::kValidating: return "validating";
    case Stage::kWriting: return "writing";
    case Stage::kDone: return "done";
    case Stage::kFailed: return "failed";
  }
  return "?";
}

TrainingResult train(const TrainingSpec& spec, const ProgressSink& progress) {
  const auto t0 = Clock::now();
  const unsigned threads = spec.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : spec.threads;
  if (progress) progress({Stage::kLoading, "", 0.0, 0.0, -1.0, "reading " + spec.base.string()});
  const aero::AeroDb base = aero::read_aerodb(spec.base);
  for (const auto& g : spec.groups)
    for (auto c : g.coefficients)
      if (!base.find({c, g.term}))
        throw std::runtime_error(spec.source.string() + ": the base database " + spec.base.string() + " has no table " +
                                 aero::table_name({c, g.term}) + " to write the fused values into");

  std::vector<LoadedDataset> datasets;
  for (const auto& d : spec.datasets) datasets.push_back(load_dataset(d, base.reference()));
  auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < spec.datasets.size(); ++i)
      if (spec.datasets[i].name == name) return i;
    throw std::out_of_range(name);
  };

  surrogate::KrigingOptions common;
  common.correlation = spec.kernel;
  common.theta_lower = spec.theta_lower;
  common.theta_upper = spec.theta_upper;
  common.starts = spec.starts;
  common.threads = 1;  // the models run in parallel instead
  common.nugget = spec.nugget;
  common.estimate_nugget = spec.estimate_nugget;
  auto options_for = [&](aero::Term term, const std::string& dataset_name) {
    surrogate::KrigingOptions o = common;
    o.dataset_name = dataset_name;
    if (term == aero::Term::kBase) {
      o.input_lower = Eigen::Vector2d(spec.domain.alpha_min_rad, 0.0);
      o.input_upper = Eigen::Vector2d(spec.domain.alpha_max_rad, spec.domain.beta_max_rad);
    } else {
      o.input_lower = Eigen::VectorXd::Constant(1, spec.domain.alpha_min_rad);
      o.input_upper = Eigen::VectorXd::Constant(1, spec.domain.alpha_max_rad);
    }
    return o;
  };
  ExtractOptions training{spec.holdout, false};
  ExtractOptions held{spec.holdout, true};

  // Every LF model once (a source may serve several groups only through distinct tables), then the fused ones.
  std::vector<LowJob> low_jobs;
  std::vector<HighJob> high_jobs;
  for (std::size_t g = 0; g < spec.groups.size(); ++g) {
    for (auto c : spec.groups[g].coefficients) {
      high_jobs.push_back({g, c});
      for (const auto& l : spec.groups[g].low)
        low_jobs.push_back({l + ":" + aero::table_name({c, spec.groups[g].term}), index_of(l), {c, spec.groups[g].term}});
    }
  }
  // EHK jobs also fit the HF-only kriging they are compared with.
  ProgressTracker tracker(progress, low_jobs.size() + high_jobs.size() * (spec.method == Method::kEhk ? 2 : 1), threads);

  TrainingResult result{base, {}, {}, {}, {}, 0, 0, 0, threads};
  std::vector<std::optional<surrogate::Kriging>> low_models(low_jobs.size());
  const auto t_low = Clock::now();
  run_parallel(low_jobs.size(), threads, [&](std::size_t i) {
    const auto& job = low_jobs[i];
    const auto data = extract(datasets[job.dataset], job.table.term, job.table.coefficient, training);
    if (constant(data.y)) {
      tracker.finished(Stage::kFittingLow, job.key + " (constant, not used)", 0.0);
      return;
    }
    low_models[i] = surrogate::Kriging::fit(data.X, data.y, options_for(job.table.term, data.name));
    tracker.finished(Stage::kFittingLow, job.key, low_models[i]->diagnostics().log_likelihood);
  });
  result.low_seconds = seconds_since(t_low);
  for (std::size_t i = 0; i < low_jobs.size(); ++i)
    if (low_models[i]) result.low_models.emplace(low_jobs[i].key, *low_models[i]);

  std::vector<std::optional<FusedModel>> fused(high_jobs.size());
  std::vector<TableReport> reports(high_jobs.size());
  const auto t_high = Clock::now();
  run_parallel(high_jobs.size(), threads, [&](std::size_t i) {
    const auto& job = high_jobs[i];
    const auto& group = spec.groups[job.group];
    const aero::TableId id{job.coefficient, group.term};
    const std::string table = aero::table_name(id);
    const auto& hf_set = datasets[index_of(group.high)];
    const auto hf = extract(hf_set, group.term, job.coefficient, training);
    const auto hf_held = extract(hf_set, group.term, job.coefficient, held);
    Eigen::VectorXd high_only_held;  // the HF source alone at the held-out samples (EHK only)
    const auto t_fit = Clock::now();
    TableReport r;
    r.table = id;
    r.high = group.high;
    r.low = group.low;
    r.high_samples = static_cast<int>(hf.y.size());
    // An odd coefficient is zero at beta 0 by symmetry: HF samples there carry no information about it (only the
    // mesh's asymmetry), and with none elsewhere the fusion could only fit noise (rho in the thousands).
    if (group.term == aero::Term::kBase && is_odd_in_beta(job.coefficient)) {
      int off_axis = 0;
      for (Eigen::Index k = 0; k < hf.X.rows(); ++k) off_axis += hf.X(k, 1) > 1e-6 ? 1 : 0;
      const int needed = static_cast<int>(group.low.size()) + 2;
      if (off_axis < needed) {
        r.warnings.push_back(group.high + " has " + std::to_string(off_axis) + " samples off beta 0 (" + std::to_string(needed) +
                             " needed) for the odd coefficient " + std::string(aero::name(job.coefficient)) +
                             ": not fused, the base table is kept");
        r.fit_seconds = seconds_since(t_fit);
        reports[i] = std::move(r);
        tracker.finished(Stage::kFittingHigh, table + " (kept)", 0.0);
        if (spec.method == Method::kEhk) tracker.finished(Stage::kFittingHigh, table + " (kept)", 0.0);
        return;
      }
    }
    if (constant(hf.y)) {
      r.warnings.push_back(group.high + " is constant for " + table + ": nothing to fuse, the base table is kept");
      r.fit_seconds = seconds_since(t_fit);
      reports[i] = std::move(r);
      tracker.finished(Stage::kFittingHigh, table + " (kept)", 0.0);
      if (spec.method == Method::kEhk) tracker.finished(Stage::kFittingHigh, table + " (kept)", 0.0);
      return;
    }
    std::vector<std::string> lows;
    for (const auto& l : group.low) {
      if (result.low_models.count(l + ":" + table))
        lows.push_back(l);
      else
        r.warnings.push_back(l + " is constant for " + table + " and was left out");
    }
    if (spec.method == Method::kEhk && lows.empty()) {
      fused[i].emplace(id, surrogate::Kriging::fit(hf.X, hf.y, options_for(group.term, hf.name)));
      r.warnings.push_back("no LF source varies for " + table + ": kriging on " + group.high + " alone");
      tracker.finished(Stage::kFittingHigh, table, fused[i]->log_likelihood());
      tracker.finished(Stage::kFittingHigh, table, fused[i]->log_likelihood());
      r.high_only_loo_rmse = fused[i]->leave_one_out().rmse;
    } else if (spec.method == Method::kEhk) {
      for (const auto& l : lows) {
        const auto& m = result.low_models.at(l + ":" + table);
        SourceError at_hf{l, rmse(m.predict(hf.X, false).value, hf.y), static_cast<int>(hf.y.size())};
        r.low_at_high.push_back(at_hf);
        if (hf_held.y.size() > 0)
          r.holdout_low.push_back({l, rmse(m.predict(hf_held.X, false).value, hf_held.y), static_cast<int>(hf_held.y.size())});
      }
      auto fit_with = [&](const std::vector<std::string>& names) {
        std::vector<surrogate::Kriging> lf;
        for (const auto& l : names) lf.push_back(result.low_models.at(l + ":" + table));
        return surrogate::Ehk::fit(hf, lf, options_for(group.term, hf.name));
      };
      std::vector<std::string> chosen = lows;
      std::optional<surrogate::Ehk> best;
      if (spec.low_selection == TrainingSpec::LowSelection::kLeaveOneOut) {
        double best_loo = std::numeric_limits<double>::infinity();
        std::string tried;
        const std::size_t max_sources = hf.y.size() > 2 ? static_cast<std::size_t>(hf.y.size() - 2) : 1;
        for (unsigned mask = 1; mask < (1u << lows.size()); ++mask) {
          std::vector<std::string> subset;
          for (std::size_t j = 0; j < lows.size(); ++j)
            if (mask & (1u << j)) subset.push_back(lows[j]);
          if (subset.size() > max_sources) continue;
          auto candidate = fit_with(subset);
          const double loo = candidate.leave_one_out().rmse;
          std::string label;
          for (const auto& n : subset) label += (label.empty() ? "" : "+") + n;
          tried += (tried.empty() ? "" : ", ") + label + " " + std::to_string(loo);
          if (loo < best_loo) {
            best_loo = loo;
            chosen = subset;
            best.emplace(std::move(candidate));
          }
        }
        r.warnings.push_back("LF sources chosen by leave-one-out RMSE: " + tried);
      } else {
        best.emplace(fit_with(lows));
      }
      r.low = chosen;
      for (const auto& l : chosen) r.low_samples.push_back(result.low_models.at(l + ":" + table).sample_count());
      auto ehk = std::move(*best);
      for (double rho : ehk.rho()) r.rho.push_back(rho);
      fused[i].emplace(id, std::move(ehk), chosen);
      tracker.finished(Stage::kFittingHigh, table, fused[i]->log_likelihood());
      const auto alone = surrogate::Kriging::fit(hf.X, hf.y, options_for(group.term, hf.name + " alone"));
      r.high_only_loo_rmse = alone.leave_one_out().rmse;
      if (hf_held.y.size() > 0) {
        const Eigen::VectorXd p = alone.predict(hf_held.X, false).value;
        r.holdout_high_only_rmse = rmse(p, hf_held.y);
        high_only_held = p;
      }
      tracker.finished(Stage::kFittingHigh, table + " (" + group.high + " alone)", alone.diagnostics().log_likelihood);
    } else {
      fused[i].emplace(id, surrogate::Kriging::fit(hf.X, hf.y, options_for(group.term, hf.name)));
      tracker.finished(Stage::kFittingHigh, table, fused[i]->log_likelihood());
    }
    const auto& m = *fused[i];
    r.loo_rmse = m.leave_one_out().rmse;
    r.process_variance = m.process_variance();
    r.log_likelihood = m.log_likelihood();
    for (const auto& w : m.diagnostics().warnings) r.warnings.push_back(w);
    if (hf_held.y.size() > 0) {
      r.holdout_samples = static_cast<int>(hf_held.y.size());
      Eigen::VectorXd p(hf_held.y.size());
      for (Eigen::Index k = 0; k < p.size(); ++k) p[k] = m.predict(hf_held.X.row(k).transpose()).value;
      r.holdout_rmse = rmse(p, hf_held.y);
      for (Eigen::Index k = 0; k < p.size(); ++k) {
        HeldOutPoint h;
        for (Eigen::Index c = 0; c < hf_held.X.cols(); ++c) h.x.push_back(hf_held.X(k, c));
        h.hf = hf_held.y[k];
        h.fused = p[k];
        if (high_only_held.size() == p.size()) h.high_only = high_only_held[k];
        r.holdout_points.push_back(std::move(h));
      }
    }
    r.fit_seconds = seconds_since(t_fit);
    reports[i] = std::move(r);
  });
  result.high_seconds = seconds_since(t_high);

  if (progress) progress({Stage::kWriting, "", 0.96, 0.0, -1.0, "assembling the tables"});
  for (auto& f : fused)
    if (f) result.models.push_back(std::move(*f));
  result.tables = std::move(reports);
  AssembleOptions ao;
  ao.domain = spec.domain;
  double mach_ref = 0.0;
  for (const auto& g : spec.groups)
    if (g.term == aero::Term::kBase) mach_ref = mach_of_samples(datasets[index_of(g.high)].data);
  ao.mach_reference = mach_ref;
  for (const auto& g : spec.groups)
    if (aero::is_control(g.term)) ao.probe_deflection_rad[g.term] = probe_deflection(datasets[index_of(g.high)].data, g.term);

  std::string provenance = "surrogate-trainer (" + std::string(spec.method == Method::kEhk ? "EHK" : "kriging") +
                           ", libs/aero_fusion of aam-vdt " VDT_VERSION ") from spec " + spec.source.filename().string() + " sha256 " + spec.sha256 +
                           "; base " + base.info().id + "@" + base.info().version + " sha256 " +
                           aero::content_checksum(base) + "; datasets:";
  for (const auto& d : datasets) provenance += " " + d.spec.name + " (" + d.data.header.id + ", sha256 " + d.sha256 + ")";
  provenance += "; variance = kriging MSE inside the fusion domain";
  result.db = assemble(base, result.models, {spec.database_id, spec.database_version, provenance}, ao);
  result.datasets = std::move(datasets);
  result.seconds = seconds_since(t0);
  return result;
}

}  // namespace vdt::aero_fusion
