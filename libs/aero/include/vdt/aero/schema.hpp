#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

// The vocabulary of an AeroDB: which coefficients exist, which terms build them up, which axes a table may
// have. docs/AERODB.md is the reference; the enumeration order here is the canonical table order of the file
// format.
namespace vdt::aero {

enum class Coefficient : std::uint8_t { kCL, kCD, kCm, kCY, kCl, kCn };
inline constexpr int kCoefficientCount = 6;

// kBase: C_i0(alpha, beta, M); rate terms are derivatives multiplied by a non-dimensional rate; control terms
// are increments tabulated against the deflection (so they may be non-linear in it).
enum class Term : std::uint8_t { kBase, kPitchRate, kRollRate, kYawRate, kElevator, kAileron, kRudder };
inline constexpr int kTermCount = 7;

enum class AxisKind : std::uint8_t { kAlpha, kBeta, kMach, kDelta };
inline constexpr int kAxisKindCount = 4;

// The query quantities an axis can be bound to; a delta axis binds to the deflection of its table's surface.
enum class Variable : std::uint8_t { kAlpha, kBeta, kMach, kDeltaE, kDeltaA, kDeltaR };
inline constexpr int kVariableCount = 6;

std::string_view name(Coefficient c) noexcept;  // "CL", "CD", "Cm", "CY", "Cl", "Cn"
std::string_view name(Term t) noexcept;         // "0", "q", "p", "r", "de", "da", "dr"
std::string_view name(AxisKind k) noexcept;     // "alpha", "beta", "mach", "delta"
std::string_view name(Variable v) noexcept;     // "alpha", "beta", "mach", "delta_e", "delta_a", "delta_r"
std::string_view unit(AxisKind k) noexcept;     // "rad" for angles, "1" for Mach

std::optional<AxisKind> parse_axis_kind(std::string_view text) noexcept;

struct TableId {
  Coefficient coefficient;
  Term term;
  friend bool operator==(const TableId&, const TableId&) = default;
};

std::string table_name(TableId id);  // e.g. "Cm_de", "CL_0"
std::optional<TableId> parse_table_name(std::string_view text) noexcept;

bool is_longitudinal(Coefficient c) noexcept;
// Longitudinal coefficients take base, q and control terms; lateral ones base, p, r and control terms.
bool term_allowed(TableId id) noexcept;
// The minimum complete KP-2-style buildup: every base table, the nine classical damping derivatives,
// elevator on (CL, CD, Cm), aileron and rudder on (CY, Cl, Cn).
bool term_required(TableId id) noexcept;
bool is_control(Term t) noexcept;
// Control tables need a delta axis; other tables must not have one. Rate tables may not depend on beta
// (the buildup evaluates damping at the current alpha and Mach only).
bool axis_allowed(Term t, AxisKind k) noexcept;
Variable bound_variable(Term t, AxisKind k) noexcept;

// Inputs of one coefficient evaluation. Angles in radians; rates non-dimensional:
// p_hat = b p / (2V), q_hat = c q / (2V), r_hat = b r / (2V) (note: r with b, not the c the seed paper
// prints). Deflections are the elevator-, aileron- and rudder-equivalent angles (conventions in
// docs/AERODB.md).
struct AeroQuery {
  double alpha = 0.0;
  double beta = 0.0;
  double mach = 0.0;
  double p_hat = 0.0;
  double q_hat = 0.0;
  double r_hat = 0.0;
  double delta_e = 0.0;
  double delta_a = 0.0;
  double delta_r = 0.0;
};

// Which query quantities fell outside a table's breakpoints (and were clamped to the edge), and whether any
// input was not finite (the result is then NaN). A clamped result is usable but must not be trusted silently.
class QueryFlags {
 public:
  void set_clamped(Variable v) noexcept { bits_ |= bit(v); }
  void set_non_finite() noexcept { bits_ |= kNonFiniteBit; }
  void merge(QueryFlags other) noexcept { bits_ |= other.bits_; }
  bool clamped(Variable v) const noexcept { return (bits_ & bit(v)) != 0; }
  bool any_clamped() const noexcept { return (bits_ & ~kNonFiniteBit) != 0; }
  bool non_finite_input() const noexcept { return (bits_ & kNonFiniteBit) != 0; }
  bool ok() const noexcept { return bits_ == 0; }
  std::uint16_t bits() const noexcept { return bits_; }
  std::string describe() const;  // e.g. "clamped: alpha, delta_e" or "ok"

 private:
  static constexpr std::uint16_t kNonFiniteBit = 0x8000;
  static constexpr std::uint16_t bit(Variable v) noexcept {
    return static_cast<std::uint16_t>(1u << static_cast<unsigned>(v));
  }
  std::uint16_t bits_ = 0;
};

// Force coefficients in wind axes (CD along -x_wind, CY along +y_wind, CL along -z_wind); moment coefficients
// in body FRD axes about the database's moment reference point.
struct Coefficients {
  double CL = 0.0;
  double CD = 0.0;
  double Cm = 0.0;
  double CY = 0.0;
  double Cl = 0.0;
  double Cn = 0.0;
  QueryFlags flags;

  double& operator[](Coefficient c) noexcept;
  double operator[](Coefficient c) const noexcept;
};

}  // namespace vdt::aero
