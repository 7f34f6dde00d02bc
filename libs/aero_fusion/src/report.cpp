#include "vdt/aero_fusion/report.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/plot/plot.hpp"

namespace vdt::aero_fusion {
namespace {

using nlohmann::ordered_json;
constexpr double kDeg = 180.0 / std::numbers::pi;

ordered_json number_or_null(double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); }

std::string fmt(double x) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream o;
  o << std::setprecision(3) << std::scientific << x;
  return o.str();
}

const FusedModel* model_of(const TrainingResult& r, aero::TableId id) {
  for (const auto& m : r.models)
    if (m.table() == id) return &m;
  return nullptr;
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error(file.string() + ": cannot write the training report");
}

// A "+" marker per point: two short strokes separated by NaN breaks (the chart draws lines only).
plot::Series markers(std::string label, const std::vector<double>& x, const std::vector<double>& y, double dx,
                     double dy, plot::Color color) {
  plot::Series s{std::move(label), {}, {}, color, 2};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < x.size(); ++i) {
    s.x.insert(s.x.end(), {x[i] - dx, x[i] + dx, nan, x[i], x[i], nan});
    s.y.insert(s.y.end(), {y[i], y[i], nan, y[i] - dy, y[i] + dy, nan});
  }
  return s;
}

}  // namespace

std::string summary_table(const TrainingResult& r) {
  std::ostringstream o;
  o << "| table | HF (n) | LF sources (n) | LOO RMSE fused | LOO RMSE HF alone | LF alone at HF samples | rho | held-out RMSE fused / HF alone (n) |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const auto& t : r.tables) {
    o << "| " << aero::table_name(t.table) << " | " << t.high << " (" << t.high_samples << ") | ";
    for (std::size_t j = 0; j < t.low.size(); ++j)
      o << (j ? ", " : "") << t.low[j] << " (" << (j < t.low_samples.size() ? t.low_samples[j] : 0) << ")";
    o << " | " << fmt(t.loo_rmse) << " | " << fmt(t.high_only_loo_rmse) << " | ";
    for (std::size_t j = 0; j < t.low_at_high.size(); ++j)
      o << (j ? ", " : "") << t.low_at_high[j].source << " " << fmt(t.low_at_high[j].rmse);
    o << " | ";
    for (std::size_t j = 0; j < t.rho.size(); ++j) o << (j ? ", " : "") << std::setprecision(3) << std::fixed << t.rho[j];
    o << std::defaultfloat << " | ";
    if (t.holdout_samples > 0)
      o << fmt(t.holdout_rmse) << " / " << fmt(t.holdout_high_only_rmse) << " (" << t.holdout_samples << ")";
    else
      o << "-";
    o << " |\n";
  }
  return o.str();
}

ReportFiles write_report(const TrainingSpec& spec, const TrainingResult& r, const std::string& command) {
  std::filesystem::create_directories(spec.report_dir);
  ReportFiles files{spec.report_dir / "report.json", spec.report_dir / "report.md", spec.report_dir / "seed_figure.png",
                    spec.report_dir / "seed_figure.csv"};

  ordered_json j;
  j["format"] = "vdt-training-report";
  j["command"] = command;
  j["spec"] = {{"file", spec.source.string()}, {"sha256", spec.sha256}};
  j["database"] = {{"id", r.db.info().id}, {"version", r.db.info().version}, {"checksum", aero::content_checksum(r.db)},
                   {"file", spec.output.string()}};
  j["method"] = spec.method == Method::kEhk ? "ehk" : "kriging";
  j["seconds"] = {{"total", r.seconds}, {"low_fidelity_models", r.low_seconds}, {"fused_models", r.high_seconds}};
  j["threads"] = r.threads;
  ordered_json ds = ordered_json::array();
  for (const auto& d : r.datasets)
    ds.push_back({{"name", d.spec.name}, {"file", d.spec.file.string()}, {"id", d.data.header.id},
                  {"source", d.data.header.source}, {"sha256", d.sha256}, {"samples", d.data.samples.size()}});
  j["datasets"] = ds;
  ordered_json tables = ordered_json::array();
  for (const auto& t : r.tables) {
    ordered_json lows = ordered_json::array();
    for (std::size_t k = 0; k < t.low.size(); ++k) {
      ordered_json l{{"name", t.low[k]}};
      if (k < t.low_samples.size()) l["samples"] = t.low_samples[k];
      if (k < t.rho.size()) l["rho"] = t.rho[k];
      lows.push_back(l);
    }
    ordered_json alone = ordered_json::array(), held = ordered_json::array();
    for (const auto& e : t.low_at_high) alone.push_back({{"source", e.source}, {"rmse", number_or_null(e.rmse)}, {"samples", e.samples}});
    for (const auto& e : t.holdout_low) held.push_back({{"source", e.source}, {"rmse", number_or_null(e.rmse)}, {"samples", e.samples}});
    ordered_json points = ordered_json::array();
    for (const auto& h : t.holdout_points)
      points.push_back({{"x", h.x}, {"hf", h.hf}, {"fused", h.fused}, {"hf_alone", number_or_null(h.high_only)}});
    tables.push_back({{"table", aero::table_name(t.table)},
                      {"high", t.high},
                      {"high_samples", t.high_samples},
                      {"low", lows},
                      {"low_alone_at_high_samples", alone},
                      {"holdout_low_alone", held},
                      {"loo_rmse", number_or_null(t.loo_rmse)},
                      {"high_only_loo_rmse", number_or_null(t.high_only_loo_rmse)},
                      {"holdout_samples", t.holdout_samples},
                      {"holdout_rmse", number_or_null(t.holdout_rmse)},
                      {"holdout_high_only_rmse", number_or_null(t.holdout_high_only_rmse)},
                      {"holdout_points", points},
                      {"process_variance", t.process_variance},
                      {"log_likelihood", t.log_likelihood},
                      {"fit_seconds", t.fit_seconds},
                      {"warnings", t.warnings}});
  }
  j["tables"] = tables;
  write_text(files.json, j.dump(1) + "\n");

  // The seed's figure: CL and Cm at beta 0 against alpha.
  const aero::Coefficient shown[] = {aero::Coefficient::kCL, aero::Coefficient::kCm};
  std::vector<plot::Chart> charts;
  std::ostringstream csv;
  csv << "series,coefficient,alpha_deg,value,sigma\n";
  csv << std::setprecision(17);
  for (auto c : shown) {
    const std::string cname(aero::name(c));
    plot::Chart chart({cname + " against alpha at beta 0: every source and the " +
                           std::string(spec.method == Method::kEhk ? "EHK" : "kriging") + " result (2-sigma band)",
                       {"alpha (deg)", spec.domain.alpha_min_rad * kDeg - 5, spec.domain.alpha_max_rad * kDeg + 5},
                       {cname, std::nullopt, std::nullopt}, 1200, 420});
    std::size_t colour = 0;
    double span = 0.0;
    struct Points {
      std::string label;
      std::vector<double> x, y;
      plot::Color color;
    };
    std::vector<Points> points;  // drawn last, on top
    for (const auto& d : r.datasets) {
      std::vector<std::pair<double, double>> pts;
      for (const auto& s : d.data.samples) {
        const auto v = s.get(aero_data::kOutputs[static_cast<std::size_t>(c)]);
        bool zero_inputs = s.value_or(aero_data::Column::kBeta, 0.0) == 0.0;
        for (auto in : {aero_data::Column::kPHat, aero_data::Column::kQHat, aero_data::Column::kRHat,
                        aero_data::Column::kDeltaE, aero_data::Column::kDeltaA, aero_data::Column::kDeltaR})
          zero_inputs = zero_inputs && s.value_or(in, 0.0) == 0.0;
        if (v && zero_inputs) pts.emplace_back(s.value_or(aero_data::Column::kAlpha, 0.0) * kDeg, *v);
      }
      std::sort(pts.begin(), pts.end());
      std::vector<double> x, y;
      for (auto [a, v] : pts) {
        x.push_back(a);
        y.push_back(v);
        span = std::max(span, std::abs(v));
        csv << d.spec.name << "," << cname << "," << a << "," << v << ",\n";
      }
      const auto color = plot::palette(colour++);
      if (d.data.header.fidelity == aero_data::Fidelity::kHigh || x.size() < 8)
        points.push_back({d.spec.name + " (" + d.data.header.source + ")", x, y, color});
      else
        chart.add({d.spec.name + " (" + d.data.header.source + ")", x, y, color, 1});
    }
    if (const FusedModel* m = model_of(r, {c, aero::Term::kBase})) {
      plot::Series mean{"fused", {}, {}, {0, 0, 0}, 3}, lo{"fused - 2 sigma", {}, {}, {120, 120, 120}, 1},
          hi{"fused + 2 sigma", {}, {}, {120, 120, 120}, 1};
      for (double a = spec.domain.alpha_min_rad; a <= spec.domain.alpha_max_rad + 1e-12; a += 0.25 / kDeg) {
        const auto p = m->predict(Eigen::Vector2d(a, 0.0));
        const double sd = std::sqrt(std::max(0.0, p.mse));
        mean.x.push_back(a * kDeg);
        mean.y.push_back(p.value);
        lo.x.push_back(a * kDeg);
        lo.y.push_back(p.value - 2 * sd);
        hi.x.push_back(a * kDeg);
        hi.y.push_back(p.value + 2 * sd);
        csv << "fused," << cname << "," << a * kDeg << "," << p.value << "," << sd << "\n";
      }
      chart.add(std::move(lo));
      chart.add(std::move(hi));
      chart.add(std::move(mean));
    }
    for (auto& p : points) {
      auto series = markers(p.label + ", samples", p.x, p.y, 1.0, 0.05 * std::max(span, 0.1), p.color);
      series.line_width = 3;
      chart.add(std::move(series));
    }
    charts.push_back(std::move(chart));
  }
  // Each LF source's contribution rho_j y_LFj(alpha, 0) to the fused CL: where the fusion leans on which source.
  if (const FusedModel* m = model_of(r, {aero::Coefficient::kCL, aero::Term::kBase}); m && m->is_ehk()) {
    plot::Chart chart({"CL at beta 0: each low-fidelity source's contribution rho_j y_LF,j to the EHK trend",
                       {"alpha (deg)", spec.domain.alpha_min_rad * kDeg - 5, spec.domain.alpha_max_rad * kDeg + 5},
                       {"rho_j y_LF,j", std::nullopt, std::nullopt}, 1200, 360});
    const auto rho = m->ehk()->rho();
    for (std::size_t k = 0; k < m->low_names().size(); ++k) {
      const auto& lf = r.low_models.at(m->low_names()[k] + ":CL_0");
      plot::Series s{m->low_names()[k] + " (rho " + std::to_string(rho[static_cast<Eigen::Index>(k)]).substr(0, 6) + ")", {}, {},
                     plot::palette(k + 1), 2};
      for (double a = spec.domain.alpha_min_rad; a <= spec.domain.alpha_max_rad + 1e-12; a += 0.25 / kDeg) {
        const double v = rho[static_cast<Eigen::Index>(k)] * lf.predict(Eigen::Vector2d(a, 0.0));
        s.x.push_back(a * kDeg);
        s.y.push_back(v);
        csv << "rho*" << m->low_names()[k] << ",CL," << a * kDeg << "," << v << ",\n";
      }
      chart.add(std::move(s));
    }
    charts.push_back(std::move(chart));
  }
  plot::save_stacked_png(charts, files.figure);
  write_text(files.figure_data, csv.str());

  std::ostringstream md;
  md << "# Training report: " << r.db.info().id << " " << r.db.info().version << "\n\n"
     << "Command: `" << command << "`\n\n"
     << "Spec `" << spec.source.string() << "` (sha256 " << spec.sha256 << "); method "
     << (spec.method == Method::kEhk ? "EHK" : "kriging") << "; " << r.threads << " threads; " << std::fixed
     << std::setprecision(1) << r.seconds << " s in all (LF models " << r.low_seconds << " s, fused models "
     << r.high_seconds << " s).\n\n"
     << std::defaultfloat << "Database `" << spec.output.string() << "`, checksum sha256:" << aero::content_checksum(r.db)
     << ".\n\n## Datasets\n\n| name | file | samples | sha256 |\n|---|---|---|---|\n";
  for (const auto& d : r.datasets)
    md << "| " << d.spec.name << " | " << d.spec.file.filename().string() << " | " << d.data.samples.size() << " | "
       << d.sha256.substr(0, 16) << "... |\n";
  md << "\n## Errors per table\n\nRMSE in the coefficient's unit (for rate and control terms: per unit rate or per "
        "radian). LOO: leave-one-out on the HF samples at the fitted hyperparameters. 'LF alone at HF samples': the "
        "LF source's kriging model evaluated at the HF sites.\n\n"
     << summary_table(r) << "\n";
  bool any_warning = false;
  for (const auto& t : r.tables)
    for (const auto& w : t.warnings) {
      if (!any_warning) md << "## Warnings\n\n";
      any_warning = true;
      md << "- " << aero::table_name(t.table) << ": " << w << "\n";
    }
  md << "\n![seed figure](seed_figure.png)\n";
  write_text(files.markdown, md.str());
  return files;
}

}  // namespace vdt::aero_fusion
