#include "vdt/aero_fusion/spec.hpp"

#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include "vdt/config/config.hpp"
#include "vdt/hash/sha256.hpp"

namespace vdt::aero_fusion {
namespace {

using config::Node;

aero::Term parse_term(const Node& n) {
  const std::string t = n.as<std::string>();
  for (int i = 0; i < aero::kTermCount; ++i)
    if (aero::name(static_cast<aero::Term>(i)) == t) return static_cast<aero::Term>(i);
  n.fail("unknown term '" + t + "' (expected 0, q, p, r, de, da or dr)");
}

aero::Coefficient parse_coefficient(const Node& n) {
  const std::string c = n.as<std::string>();
  for (int i = 0; i < aero::kCoefficientCount; ++i)
    if (aero::name(static_cast<aero::Coefficient>(i)) == c) return static_cast<aero::Coefficient>(i);
  n.fail("unknown coefficient '" + c + "' (expected CL, CD, Cm, CY, Cl or Cn)");
}

DatasetSpec read_dataset(const Node& n, const std::set<std::string>& taken) {
  DatasetSpec d;
  d.name = n.get<std::string>("name");
  if (d.name.empty() || d.name.size() > 32) n.child("name").fail("a dataset name has 1 to 32 characters");
  if (taken.count(d.name)) n.child("name").fail("dataset '" + d.name + "' is named twice");
  d.file = n.get_path("file");
  if (auto e = n.find("exclude")) {
    for (const auto& q : e->elements()) {
      const auto quality = aero_data::parse_quality(q.as<std::string>());
      if (!quality || *quality == aero_data::Quality::kUnspecified)
        q.fail("unknown quality '" + q.as<std::string>() + "' (expected converged, unconverged, extrapolated or suspect)");
      d.exclude.push_back(*quality);
    }
  }
  d.max_samples = static_cast<int>(n.get_in("max_samples", 0, 100000, 0));
  if (d.max_samples != 0 && d.max_samples < 10) n.child("max_samples").fail("use at least 10 samples, or 0 for all");
  return d;
}

GroupSpec read_group(const Node& n, const TrainingSpec& spec, Method method) {
  GroupSpec g;
  g.term = parse_term(n.child("term"));
  for (const auto& c : n.child("coefficients").elements()) {
    const auto coefficient = parse_coefficient(c);
    if (!aero::term_allowed({coefficient, g.term}))
      c.fail("the buildup has no table " + aero::table_name({coefficient, g.term}) + " (docs/AERODB.md section 2)");
    for (auto other : g.coefficients)
      if (other == coefficient) c.fail("coefficient " + std::string(aero::name(coefficient)) + " is listed twice");
    g.coefficients.push_back(coefficient);
  }
  if (g.coefficients.empty()) n.child("coefficients").fail("list at least one coefficient");
  auto known = [&](const Node& where, const std::string& name) {
    for (const auto& d : spec.datasets)
      if (d.name == name) return;
    where.fail("no dataset named '" + name + "' in training.datasets");
  };
  g.high = n.get<std::string>("high");
  known(n.child("high"), g.high);
  if (auto low = n.find("low")) {
    for (const auto& l : low->elements()) {
      const std::string name = l.as<std::string>();
      known(l, name);
      if (name == g.high) l.fail("dataset '" + name + "' cannot be both the high- and a low-fidelity source");
      for (const auto& other : g.low)
        if (other == name) l.fail("dataset '" + name + "' is listed twice");
      g.low.push_back(name);
    }
  }
  if (method == Method::kEhk && g.low.empty()) n.fail("method ehk needs at least one low-fidelity dataset in 'low'");
  if (method == Method::kKriging && !g.low.empty()) n.child("low").fail("method kriging uses the 'high' dataset only");
  return g;
}

TrainingSpec read_spec(const config::Document& doc, const std::string& text) {
  TrainingSpec s;
  s.source = doc.source();
  s.sha256 = hash::sha256_hex(text);
  const Node t = doc.root().child("training");
  const Node db = t.child("database");
  s.database_id = db.get<std::string>("id");
  if (s.database_id.empty() || s.database_id.size() > 64) db.child("id").fail("a database id has 1 to 64 characters");
  s.database_version = db.get<std::string>("version");
  if (s.database_version.empty() || s.database_version.size() > 32)
    db.child("version").fail("a database version has 1 to 32 characters");
  s.base = t.get_path("base");
  s.output = t.get_path("output");
  s.report_dir = t.get_path("report_dir");
  s.method = t.get_choice("method", {"ehk", "kriging"}, "ehk") == "ehk" ? Method::kEhk : Method::kKriging;
  s.low_selection = t.get_choice("low_selection", {"all", "leave_one_out"}, "all") == "all"
                        ? TrainingSpec::LowSelection::kAll
                        : TrainingSpec::LowSelection::kLeaveOneOut;

  std::set<std::string> names;
  for (const auto& d : t.child("datasets").elements()) {
    s.datasets.push_back(read_dataset(d, names));
    names.insert(s.datasets.back().name);
  }
  if (s.datasets.empty()) t.child("datasets").fail("list at least one dataset");
  std::set<std::string> tables;
  for (const auto& g : t.child("groups").elements()) {
    s.groups.push_back(read_group(g, s, s.method));
    for (auto c : s.groups.back().coefficients) {
      const std::string table = aero::table_name({c, s.groups.back().term});
      if (!tables.insert(table).second) g.child("coefficients").fail("table " + table + " is fitted by two groups");
    }
  }
  if (s.groups.empty()) t.child("groups").fail("list at least one group");

  const Node dom = t.child("domain");
  const auto alpha = dom.get<std::vector<double>>("alpha_deg");
  if (alpha.size() != 2 || !(alpha[0] < alpha[1]) || alpha[0] < -180 || alpha[1] > 180)
    dom.child("alpha_deg").fail("expected [min, max] in degrees, min < max, within [-180, 180]");
  constexpr double deg = std::numbers::pi / 180.0;
  s.domain.alpha_min_rad = alpha[0] * deg;
  s.domain.alpha_max_rad = alpha[1] * deg;
  s.domain.beta_max_rad = dom.get_degrees("beta_max_deg", 0.5, 90);
  s.domain.blend_rad = dom.get_degrees("blend_deg", 0, 45, 5 * deg);

  if (auto h = t.find("holdout")) {
    for (const auto& p : h->elements()) {
      const auto ab = p.as<std::vector<double>>();
      if (ab.size() != 2) p.fail("expected [alpha_deg, beta_deg]");
      s.holdout.emplace_back(ab[0] * deg, ab[1] * deg);
    }
  }
  if (auto k = t.find("kriging")) {
    s.kernel = k->get_choice("kernel", {"gaussian", "matern52"}, "gaussian") == "gaussian"
                   ? surrogate::Correlation::gaussian
                   : surrogate::Correlation::matern52;
    if (k->has("theta_bounds")) {
      const auto b = k->get<std::vector<double>>("theta_bounds");
      if (b.size() != 2 || !(b[0] > 0) || !(b[1] > b[0]))
        k->child("theta_bounds").fail("expected [lower, upper] with 0 < lower < upper");
      s.theta_lower = b[0];
      s.theta_upper = b[1];
    }
    s.starts = static_cast<int>(k->get_in("starts", 1, 64, s.starts));
    s.threads = static_cast<unsigned>(k->get_in("threads", 0, 256, 0));
    s.nugget = k->get_in("nugget", 1e-14, 1e-1, s.nugget);
    s.estimate_nugget = k->get<bool>("estimate_nugget", false);
  }
  if (auto a = t.find("advice")) {
    s.advice.count = static_cast<int>(a->get_in("count", 0, 100, 0));
    s.advice.candidates = static_cast<int>(a->get_in("candidates", 10, 100000, s.advice.candidates));
    s.advice.seed = static_cast<std::uint64_t>(a->get_in("seed", 0, 1e15, 1));
    s.advice.speed_mps = a->get_in("speed_mps", 1, 100, s.advice.speed_mps);
    s.advice.mesh_level = a->get_choice("mesh_level", {"smoke", "coarse", "medium", "fine"}, "medium");
  }
  doc.reject_unknown_keys();
  return s;
}

}  // namespace

const DatasetSpec& TrainingSpec::dataset(const std::string& name) const {
  for (const auto& d : datasets)
    if (d.name == name) return d;
  throw std::out_of_range("no dataset named '" + name + "' in the training spec " + source.string());
}

TrainingSpec load_spec(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw config::ConfigError(file.string(), 0, 0, "", "cannot open the training spec");
  std::ostringstream text;
  text << in.rdbuf();
  return read_spec(config::Document::load_file(file), text.str());
}

TrainingSpec parse_spec(const std::string& yaml_text, const std::filesystem::path& source_name) {
  return read_spec(config::Document::parse(yaml_text, source_name.string()), yaml_text);
}

}  // namespace vdt::aero_fusion
