#pragma once
// A parameter set is one table (PX4's *_params.yaml + DEFINE_PARAMETERS shape): each row names the key as it
// is written in the YAML file, the member it fills, the unit in the file and in the struct (degrees at the
// edge, radians inside), the bounds in the file's unit and what the parameter does. The same rows
// - load a file section (load_params: config::ConfigError with file, line, key, bound in the key's unit),
// - validate a set built in code (check_params: ControlParameterError, same bounds, same unit),
// - give the defaults (read from a default-constructed set: each default is written once, in the struct),
// - and write the reference (document_params -> docs/CONTROL_PARAMETERS.md, checked by a test).
// Only vdt::config is used, so the shape can serve any service's config; see docs/ARCHITECTURE.md.
#include <Eigen/Core>
#include <functional>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "vdt/config/config.hpp"
#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

// The unit a key is written in, and the one the struct holds: internal = file * factor / divisor (in that
// order: degrees convert as v * pi / 180, bit for bit what config::Node::get_degrees gives).
struct Unit {
  std::string_view file;
  std::string_view internal;
  double factor = 1.0;
  double divisor = 1.0;
  constexpr double to_internal(double file_value) const { return file_value * factor / divisor; }
  constexpr double to_file(double internal_value) const { return internal_value * divisor / factor; }
};

namespace units {
inline constexpr Unit kDeg{"deg", "rad", std::numbers::pi, 180.0};
inline constexpr Unit kDegPerS{"deg/s", "rad/s", std::numbers::pi, 180.0};
// A unit that is the same in the file and in the struct (SI, or "-" for a pure number).
constexpr Unit si(std::string_view u) {
  return Unit{u, u, 1.0, 1.0};
}
}  // namespace units

// A number (or a roll/pitch/yaw triple, each element within the bounds).
template <class P>
struct Param {
  std::string_view key;
  std::variant<double P::*, Eigen::Vector3d P::*> member;
  Unit unit;
  double min;  // in the file's unit
  double max;
  std::string_view description;
};

// One of a fixed set of words, held as an enum.
template <class P>
struct Choice {
  std::string_view key;
  std::vector<std::string_view> words;
  std::function<std::optional<std::string_view>(const P&)> get;  // nullopt: the value is none of the words
  std::function<void(P&, std::string_view)> set;
  std::string_view description;
};

template <class P, class E>
Choice<P> choice(std::string_view key, E P::*member, std::vector<std::pair<std::string_view, E>> words,
                 std::string_view description) {
  std::vector<std::string_view> names;
  for (const auto& w : words) names.push_back(w.first);
  auto get = [member, words](const P& p) -> std::optional<std::string_view> {
    for (const auto& w : words)
      if (p.*member == w.second) return w.first;
    return std::nullopt;
  };
  auto set = [member, words](P& p, std::string_view word) {
    for (const auto& w : words)
      if (w.first == word) p.*member = w.second;
  };
  return Choice<P>{key, std::move(names), std::move(get), std::move(set), description};
}

// A rule between two numbers of one set: key >= other + margin, or key <= other - margin (margin in the
// file's unit of `other`). The error names `key`.
enum class Relation { kAtLeast, kAtMost };
struct Order {
  std::string_view key;
  Relation relation;
  std::string_view other;
  double margin = 0.0;
};

// One row of the generated reference.
struct ParamDocRow {
  std::string key, unit, default_value, range, description;
};
struct ParamDocSection {
  std::string path;
  std::string summary;
  std::vector<ParamDocRow> rows;
  std::vector<std::string> rules;
};
using ParamDoc = std::vector<ParamDocSection>;

// A nested set (a section of the file), type-erased so that a table can hold sections of other types.
template <class P>
struct Section {
  std::string_view key;
  std::function<void(const config::Node&, P&)> load;
  std::function<void(const P&, const std::string&)> check;
  std::function<void(const P&, const std::string&, ParamDoc&)> document;
};

template <class P>
struct ParamSet {
  std::string_view path;     // where the set sits in the gains file: the prefix of its check_params messages
  std::string_view summary;  // one sentence for the reference
  std::vector<Param<P>> params;
  std::vector<Choice<P>> choices{};
  std::vector<Order> orders{};
  std::vector<Section<P>> sections{};
};

// ---- helpers shared by every table (param_table.cpp) ----
namespace param_detail {
std::string join_path(const std::string& path, std::string_view key);
std::string format_number(double v);
// "600 deg/s"; a pure number ("-") without a unit.
std::string with_unit(double v, const Unit& u);
// Reads a number from `n`, refuses it outside [min, max] (file unit) with the bound in that unit; returns it
// in the struct's unit.
double read_number(const config::Node& n, const Unit& u, double min, double max);
// Finite and within [min, max] converted to the struct's unit, else ControlParameterError with the value and
// the bounds in the file's unit.
void check_number(const std::string& path, double internal, const Unit& u, double min, double max);
// "must be at least fixed_wing.tecs.airspeed_min_mps (15 m/s)": values in the file's unit.
std::string order_reason(const Order& o, const Unit& u, const std::string& other_path, double other_internal);
[[noreturn]] void order_violated(const std::string& path, double internal, const Unit& u,
                                 const std::string& reason);
[[noreturn]] void bad_choice(const std::string& path, const std::vector<std::string_view>& words);
std::string rule_text(const Order& o, const Unit& u);
}  // namespace param_detail

template <class P>
const Param<P>* find_param(const ParamSet<P>& set, std::string_view key) {
  for (const auto& p : set.params)
    if (p.key == key) return &p;
  return nullptr;
}

template <class P>
double scalar_of(const Param<P>& p, const P& v) {
  return v.*std::get<double P::*>(p.member);
}

// The first rule of the set that `v` breaks, or nullptr.
template <class P>
const Order* broken_order(const ParamSet<P>& set, const P& v) {
  for (const auto& o : set.orders) {
    const Param<P>* a = find_param(set, o.key);
    const Param<P>* b = find_param(set, o.other);
    if (!a || !b) throw std::logic_error("a parameter rule names an unknown key: " + std::string(o.key));
    const double x = scalar_of(*a, v);
    const double y = scalar_of(*b, v);
    const double m = b->unit.to_internal(o.margin);
    if (!(o.relation == Relation::kAtLeast ? x >= y + m : x <= y - m)) return &o;
  }
  return nullptr;
}

template <class P>
std::string order_reason(const ParamSet<P>& set, const Order& o, const P& v, const std::string& path) {
  const Param<P>& b = *find_param(set, o.other);
  return param_detail::order_reason(o, find_param(set, o.key)->unit, param_detail::join_path(path, o.other),
                                    scalar_of(b, v));
}

// Rules between numbers of the set; throws ControlParameterError naming the key.
template <class P>
void check_orders(const ParamSet<P>& set, const P& v, const std::string& path) {
  if (const Order* o = broken_order(set, v)) {
    const Param<P>& a = *find_param(set, o->key);
    param_detail::order_violated(param_detail::join_path(path, o->key), scalar_of(a, v), a.unit,
                                 order_reason(set, *o, v, path));
  }
}

// Validates a set built in code (or loaded): bounds, words, rules, nested sets.
template <class P>
void check_params(const ParamSet<P>& set, const P& v, const std::string& path) {
  for (const auto& p : set.params) {
    const std::string key = param_detail::join_path(path, p.key);
    if (const auto* m = std::get_if<double P::*>(&p.member)) {
      param_detail::check_number(key, v.*(*m), p.unit, p.min, p.max);
    } else {
      const Eigen::Vector3d& x = v.*std::get<Eigen::Vector3d P::*>(p.member);
      for (int k = 0; k < 3; ++k)
        param_detail::check_number(key + "[" + std::to_string(k) + "]", x[k], p.unit, p.min, p.max);
    }
  }
  for (const auto& c : set.choices)
    if (!c.get(v)) param_detail::bad_choice(param_detail::join_path(path, c.key), c.words);
  check_orders(set, v, path);
  for (const auto& s : set.sections) s.check(v, param_detail::join_path(path, s.key));
}

// Overwrites what the section `n` lists (every key optional), each value checked where it is read, then the
// set's rules (a broken rule is reported at the line of the key it names).
template <class P>
void load_params(const ParamSet<P>& set, const config::Node& n, P& v) {
  for (const auto& p : set.params) {
    const auto child = n.find(p.key);
    if (!child) continue;
    if (const auto* m = std::get_if<double P::*>(&p.member)) {
      v.*(*m) = param_detail::read_number(*child, p.unit, p.min, p.max);
    } else {
      const auto elements = child->elements();
      if (elements.size() != 3) child->fail("needs three values (roll, pitch, yaw)");
      Eigen::Vector3d x;
      for (int k = 0; k < 3; ++k)
        x[k] = param_detail::read_number(elements[static_cast<std::size_t>(k)], p.unit, p.min, p.max);
      v.*std::get<Eigen::Vector3d P::*>(p.member) = x;
    }
  }
  for (const auto& c : set.choices) {
    if (!n.has(c.key)) continue;
    std::vector<std::string> words(c.words.begin(), c.words.end());
    c.set(v, n.get_choice(c.key, words));
  }
  for (const auto& s : set.sections)
    if (const auto child = n.find(s.key)) s.load(*child, v);
  if (const Order* o = broken_order(set, v)) {
    const auto child = n.find(o->key);
    const std::string reason = order_reason(set, *o, v, n.path());
    const Param<P>& a = *find_param(set, o->key);
    if (!child) {
      // The key keeps its default: report at the line of the other key, which the file does set.
      const auto other = n.find(o->other);
      (other ? *other : n)
          .fail("breaks the rule on " + param_detail::join_path(n.path(), o->key) + " (default " +
                param_detail::with_unit(a.unit.to_file(scalar_of(a, v)), a.unit) + "), which " + reason);
    }
    child->fail("value " + param_detail::with_unit(a.unit.to_file(scalar_of(a, v)), a.unit) + " " + reason);
  }
}

// Appends the set's rows (defaults read from `defaults`) and those of its sections to `out`.
template <class P>
void document_params(const ParamSet<P>& set, const P& defaults, const std::string& path, ParamDoc& out) {
  if (!set.path.empty() && set.path != path)
    throw std::logic_error("parameter set '" + std::string(set.path) + "' is placed at '" + path + "'");
  ParamDocSection doc{path, std::string(set.summary), {}, {}};
  for (const auto& p : set.params) {
    std::string unit(p.unit.file);
    if (p.unit.internal != p.unit.file) unit += " (" + std::string(p.unit.internal) + " inside)";
    std::string def;
    if (const auto* m = std::get_if<double P::*>(&p.member)) {
      def = param_detail::format_number(p.unit.to_file(defaults.*(*m)));
    } else {
      const Eigen::Vector3d& x = defaults.*std::get<Eigen::Vector3d P::*>(p.member);
      def = "[" + param_detail::format_number(p.unit.to_file(x[0])) + ", " +
            param_detail::format_number(p.unit.to_file(x[1])) + ", " +
            param_detail::format_number(p.unit.to_file(x[2])) + "]";
    }
    doc.rows.push_back({std::string(p.key), unit, def,
                        param_detail::format_number(p.min) + " .. " + param_detail::format_number(p.max),
                        std::string(p.description)});
  }
  for (const auto& c : set.choices) {
    std::string words;
    for (const auto& w : c.words) words += (words.empty() ? "" : " | ") + std::string(w);
    doc.rows.push_back({std::string(c.key), "word", std::string(c.get(defaults).value_or("?")), words,
                        std::string(c.description)});
  }
  for (const auto& o : set.orders) {
    const Param<P>* b = find_param(set, o.other);
    doc.rules.push_back(param_detail::rule_text(o, b ? b->unit : units::si("")));
  }
  if (!doc.rows.empty() || !doc.rules.empty()) out.push_back(std::move(doc));
  for (const auto& s : set.sections) s.document(defaults, param_detail::join_path(path, s.key), out);
}

// A nested set held in member `m`, described by the table `table()`.
template <class P, class S>
Section<P> section(std::string_view key, S P::*m, const ParamSet<S>& (*table)()) {
  return Section<P>{key, [m, table](const config::Node& n, P& v) { load_params(table(), n, v.*m); },
                    [m, table](const P& v, const std::string& path) { check_params(table(), v.*m, path); },
                    [m, table](const P& v, const std::string& path, ParamDoc& out) {
                      document_params(table(), v.*m, path, out);
                    }};
}

// The reference as Markdown (param_table.cpp).
std::string params_markdown(const ParamDoc& doc);

}  // namespace vdt::control
