#include "vdt/aero/schema.hpp"

#include <array>

namespace vdt::aero {
namespace {

constexpr std::array<std::string_view, kCoefficientCount> kCoefficientNames = {"CL", "CD", "Cm",
                                                                               "CY", "Cl", "Cn"};
constexpr std::array<std::string_view, kTermCount> kTermNames = {"0", "q", "p", "r", "de", "da", "dr"};
constexpr std::array<std::string_view, kAxisKindCount> kAxisNames = {"alpha", "beta", "mach", "delta"};
constexpr std::array<std::string_view, kVariableCount> kVariableNames = {"alpha",   "beta",    "mach",
                                                                         "delta_e", "delta_a", "delta_r"};

template <class E>
constexpr std::size_t index(E e) noexcept {
  return static_cast<std::size_t>(e);
}

}  // namespace

std::string_view name(Coefficient c) noexcept {
  return kCoefficientNames[index(c)];
}
std::string_view name(Term t) noexcept {
  return kTermNames[index(t)];
}
std::string_view name(AxisKind k) noexcept {
  return kAxisNames[index(k)];
}
std::string_view name(Variable v) noexcept {
  return kVariableNames[index(v)];
}
std::string_view unit(AxisKind k) noexcept {
  return k == AxisKind::kMach ? "1" : "rad";
}

std::optional<AxisKind> parse_axis_kind(std::string_view text) noexcept {
  for (std::size_t i = 0; i < kAxisNames.size(); ++i) {
    if (kAxisNames[i] == text) return static_cast<AxisKind>(i);
  }
  return std::nullopt;
}

std::string table_name(TableId id) {
  return std::string(name(id.coefficient)) + "_" + std::string(name(id.term));
}

std::optional<TableId> parse_table_name(std::string_view text) noexcept {
  const auto sep = text.find('_');
  if (sep == std::string_view::npos) return std::nullopt;
  const std::string_view coefficient = text.substr(0, sep);
  const std::string_view term = text.substr(sep + 1);
  for (std::size_t c = 0; c < kCoefficientNames.size(); ++c) {
    if (kCoefficientNames[c] != coefficient) continue;
    for (std::size_t t = 0; t < kTermNames.size(); ++t) {
      if (kTermNames[t] == term) return TableId{static_cast<Coefficient>(c), static_cast<Term>(t)};
    }
  }
  return std::nullopt;
}

bool is_longitudinal(Coefficient c) noexcept {
  return c == Coefficient::kCL || c == Coefficient::kCD || c == Coefficient::kCm;
}

bool is_control(Term t) noexcept {
  return t == Term::kElevator || t == Term::kAileron || t == Term::kRudder;
}

bool term_allowed(TableId id) noexcept {
  switch (id.term) {
    case Term::kBase:
    case Term::kElevator:
    case Term::kAileron:
    case Term::kRudder:
      return true;
    case Term::kPitchRate:
      return is_longitudinal(id.coefficient);
    case Term::kRollRate:
    case Term::kYawRate:
      return !is_longitudinal(id.coefficient);
  }
  return false;
}

bool term_required(TableId id) noexcept {
  const bool longitudinal = is_longitudinal(id.coefficient);
  switch (id.term) {
    case Term::kBase:
      return true;
    case Term::kPitchRate:
    case Term::kElevator:
      return longitudinal;
    case Term::kRollRate:
    case Term::kYawRate:
    case Term::kAileron:
    case Term::kRudder:
      return !longitudinal;
  }
  return false;
}

bool axis_allowed(Term t, AxisKind k) noexcept {
  if (k == AxisKind::kDelta) return is_control(t);
  if (k == AxisKind::kBeta) return !(t == Term::kPitchRate || t == Term::kRollRate || t == Term::kYawRate);
  return true;
}

Variable bound_variable(Term t, AxisKind k) noexcept {
  switch (k) {
    case AxisKind::kAlpha:
      return Variable::kAlpha;
    case AxisKind::kBeta:
      return Variable::kBeta;
    case AxisKind::kMach:
      return Variable::kMach;
    case AxisKind::kDelta:
      break;
  }
  if (t == Term::kAileron) return Variable::kDeltaA;
  if (t == Term::kRudder) return Variable::kDeltaR;
  return Variable::kDeltaE;
}

std::string QueryFlags::describe() const {
  if (ok()) return "ok";
  std::string text;
  if (any_clamped()) {
    text = "clamped:";
    for (std::size_t v = 0; v < kVariableNames.size(); ++v) {
      if (clamped(static_cast<Variable>(v))) text += " " + std::string(kVariableNames[v]);
    }
  }
  if (non_finite_input()) text += std::string(text.empty() ? "" : "; ") + "non-finite input";
  return text;
}

double& Coefficients::operator[](Coefficient c) noexcept {
  switch (c) {
    case Coefficient::kCL:
      return CL;
    case Coefficient::kCD:
      return CD;
    case Coefficient::kCm:
      return Cm;
    case Coefficient::kCY:
      return CY;
    case Coefficient::kCl:
      return Cl;
    case Coefficient::kCn:
      break;
  }
  return Cn;
}

double Coefficients::operator[](Coefficient c) const noexcept {
  return const_cast<Coefficients&>(*this)[c];
}

}  // namespace vdt::aero
