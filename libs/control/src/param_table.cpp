#include "vdt/control/param_table.hpp"

#include <cmath>
#include <sstream>

#include "vdt/control/errors.hpp"

namespace vdt::control {
namespace param_detail {

std::string with_unit(double v, const Unit& u) {
  std::string s = format_number(v);
  if (!u.file.empty() && u.file != "-") s += " " + std::string(u.file);
  return s;
}

namespace {
std::string range_text(const Unit& u, double min, double max) {
  std::string s = "[" + format_number(min) + ", " + format_number(max) + "]";
  if (!u.file.empty() && u.file != "-") s += " " + std::string(u.file);
  return s;
}
}  // namespace

std::string join_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

double read_number(const config::Node& n, const Unit& u, double min, double max) {
  const double v = n.as<double>();
  if (v < min || v > max) n.fail("value " + with_unit(v, u) + " is outside " + range_text(u, min, max));
  return u.to_internal(v);
}

void check_number(const std::string& path, double internal, const Unit& u, double min, double max) {
  // Compared in the struct's unit against the bounds converted the way read_number converts a value, so a
  // file value on a bound (85 deg) passes here too.
  if (std::isfinite(internal) && internal >= u.to_internal(min) && internal <= u.to_internal(max)) return;
  throw ControlParameterError(path, u.to_file(internal), u.file == "-" ? std::string_view() : u.file,
                              "must lie in " + range_text(u, min, max));
}

std::string order_reason(const Order& o, const Unit& u, const std::string& other_path,
                         double other_internal) {
  std::string s = o.relation == Relation::kAtLeast ? "must be at least " : "must be at most ";
  s += other_path + " (" + with_unit(u.to_file(other_internal), u) + ")";
  if (o.margin != 0.0) s += (o.relation == Relation::kAtLeast ? " + " : " - ") + with_unit(o.margin, u);
  return s;
}

void order_violated(const std::string& path, double internal, const Unit& u, const std::string& reason) {
  throw ControlParameterError(path, u.to_file(internal), u.file == "-" ? std::string_view() : u.file, reason);
}

void bad_choice(const std::string& path, const std::vector<std::string_view>& words) {
  std::string list;
  for (const auto& w : words) list += (list.empty() ? "" : " or ") + std::string(w);
  throw ControlParameterError(path, std::nan(""), "must be " + list);
}

std::string rule_text(const Order& o, const Unit& u) {
  std::string s = "`" + std::string(o.key) + "` " + (o.relation == Relation::kAtLeast ? ">=" : "<=") + " `" +
                  std::string(o.other) + "`";
  if (o.margin != 0.0) s += (o.relation == Relation::kAtLeast ? " + " : " - ") + with_unit(o.margin, u);
  return s;
}

}  // namespace param_detail

namespace {
// A table cell: a '|' in the text would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}
}  // namespace

std::string params_markdown(const ParamDoc& doc) {
  std::ostringstream s;
  for (const auto& section : doc) {
    s << "\n## `" << section.path << "`\n\n";
    if (!section.summary.empty()) s << section.summary << "\n\n";
    if (!section.rows.empty()) {
      s << "| key | unit | default | range | description |\n|---|---|---|---|---|\n";
      for (const auto& r : section.rows)
        s << "| `" << cell(r.key) << "` | " << cell(r.unit) << " | " << cell(r.default_value) << " | "
          << cell(r.range) << " | " << cell(r.description) << " |\n";
    }
    if (!section.rules.empty()) {
      s << "\nRules between them:";
      for (const auto& r : section.rules) s << (&r == &section.rules.front() ? " " : "; ") << r;
      s << ".\n";
    }
  }
  return s.str();
}

}  // namespace vdt::control
