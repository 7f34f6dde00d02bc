#pragma once
// LiPo battery as an equivalent circuit: OCV(SOC) source, series resistance R0 and one R1-C1 pair
// for the slow sag. States: [SOC, V_rc]. Allocation-free in evaluation.

#include <span>
#include <vector>

namespace vdt::propulsion {

struct BatteryParams {
  int cells_in_series = 4;    // 4S
  int packs_in_parallel = 2;  // two packs in parallel (seed paper)
  double pack_capacity_ah = 16.0;
  // Resting cell voltage against state of charge: the widely circulated hobby LiPo chart
  // (not measured on the KP-2 packs). Strictly increasing in both columns.
  std::vector<double> ocv_soc{0.00, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50,
                              0.55, 0.60, 0.65, 0.70, 0.75, 0.80, 0.85, 0.90, 0.95, 1.00};
  std::vector<double> ocv_cell_v{3.27, 3.61, 3.69, 3.71, 3.73, 3.75, 3.77, 3.79, 3.80, 3.82, 3.84,
                                 3.85, 3.87, 3.91, 3.95, 3.98, 4.02, 4.08, 4.11, 4.15, 4.20};
  double cell_r0_ohm = 0.0030;       // per cell, estimate for a 16 Ah high-rate pack
  double cell_r1_ohm = 0.0015;       // per cell, polarisation resistance (estimate)
  double rc_time_constant_s = 30.0;  // R1 C1 (estimate; typical LiPo 10..60 s)
  double cutoff_cell_v = 3.3;        // 13.2 V for 4S

  void validate() const;  // throws ParameterError
};

struct BatteryOutput {
  double open_circuit_v = 0.0;
  double terminal_v = 0.0;
  double current_a = 0.0;      // discharge positive
  bool power_limited = false;  // demand exceeded the maximum power the circuit can deliver
  bool below_cutoff = false;   // terminal voltage under cutoff_cell_v * cells
};

class Battery {
 public:
  static constexpr int kStates = 2;
  static constexpr int kSoc = 0;
  static constexpr int kRcVoltage = 1;

  explicit Battery(const BatteryParams& params);

  // Terminal voltage and current for a bus power demand (W, discharge positive): solves
  // V_t = E - I R0 with I = P / V_t, E = OCV - V_rc, in closed form.
  BatteryOutput output(std::span<const double, kStates> x, double power_w) const;
  // dSOC/dt = -I / capacity; dV_rc/dt = I / C1 - V_rc / (R1 C1).
  void derivatives(std::span<const double, kStates> x, double current_a,
                   std::span<double, kStates> xdot) const;

  double openCircuitVoltage(double soc) const;  // pack; clamped to the table ends outside [0, 1]
  double capacityAh() const { return capacity_ah_; }
  double seriesResistance() const { return r0_; }
  double rcResistance() const { return r1_; }
  double cutoffVoltage() const { return cutoff_v_; }
  double fullVoltage() const { return openCircuitVoltage(1.0); }
  const BatteryParams& params() const { return params_; }

 private:
  BatteryParams params_;
  double capacity_ah_;
  double r0_;
  double r1_;
  double c1_;
  double cutoff_v_;
};

}  // namespace vdt::propulsion
