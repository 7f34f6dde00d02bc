#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vdt/trim/tilt_schedule.hpp"
#include "vdt/vehicle/kp2_model.hpp"

// Steady-flight trim of the assembled KP-2 model with Ipopt (docs/VEHICLE_MODEL.md, "Trim").
namespace vdt::trim {

enum class TrimStatus {
  kConverged,     // all residuals below tolerance
  kInfeasible,    // Ipopt proved local infeasibility: no trim within the bounds (reason names the limits hit)
  kNotConverged,  // the solver stopped without a feasible point (iterations, restoration failure, ...)
  kSolverError,   // Ipopt could not run (invalid option, exception)
};
std::string_view name(TrimStatus s) noexcept;

// Bounds on the trim unknowns (radians). Surfaces stay inside the servo travel with room for control.
struct TrimBounds {
  // +/-15 deg: keeps the wing out of deep stall (stall near 10 deg); beyond it a transition is not flyable.
  double pitch_min_rad = -0.2617993877991494;
  double pitch_max_rad = 0.2617993877991494;
  double roll_max_abs_rad = 0.17453292519943295;  // 10 deg
  double throttle_min = 0.0;
  double throttle_max = 1.0;
  double tilt_min_rad = 0.0;
  double tilt_max_rad = 1.5707963267948966;
  double elevator_max_abs_rad = 0.3490658503988659;  // 20 deg of the 25 deg travel
  double aileron_max_abs_rad = 0.17453292519943295;  // 10 deg
  double rudder_max_abs_rad =
      0.08726646259971647;  // 5 deg (ruddervator mix: elevator + rudder within travel)
};

struct TrimRequest {
  double airspeed_mps = 0.0;       // along the flight path, no wind; 0 = hover
  double flight_path_rad = 0.0;    // climb angle gamma (0 = level)
  double altitude_m = 100.0;       // above the NED origin (ground at z = 0); sets the ISA density
  double state_of_charge = 0.8;    // battery SOC at the trim point
  std::optional<double> tilt_rad;  // fixed front-rotor tilt; unset: solved for
  // Left/right symmetric controls: one tilt angle, equal throttles in the front and in the rear pair.
  bool symmetric = true;
  TrimBounds bounds{};
  double residual_tolerance = 1e-6;  // on each of the six body accelerations [m/s^2, rad/s^2]
  int max_iterations = 400;
  int print_level = 0;  // Ipopt's (0 silent .. 12)
  // Warm start (e.g. the previous point of a sweep). Sizes must match a TrimResult's decision vector.
  std::optional<Eigen::VectorXd> initial_guess;
};

struct TrimResult {
  TrimStatus status = TrimStatus::kSolverError;
  std::string reason;         // plain words: why it is (not) a trim
  std::string solver_status;  // Ipopt's return code name
  int iterations = 0;
  double airspeed_mps = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double alpha_rad = 0.0;
  std::array<double, 4> throttle{};
  std::array<double, 2> tilt_rad{};
  double elevator_rad = 0.0;
  double aileron_rad = 0.0;
  double rudder_rad = 0.0;
  std::array<double, 4> rotor_thrust_n{};
  double bus_power_w = 0.0;
  // u_dot, v_dot, w_dot, p_dot, q_dot, r_dot at the returned point, and their largest magnitude.
  std::array<double, 6> accelerations{};
  double residual = 0.0;
  double actuator_residual = 0.0;  // largest rotor-speed / RC-voltage imbalance (scaled, see docs)
  Eigen::VectorXd state;           // full layout:: state (25), ready for a Simulator
  vehicle::Kp2Inputs inputs{};
  vehicle::Environment environment{};
  Eigen::VectorXd decision;  // the NLP unknowns (for warm starts)

  bool ok() const noexcept { return status == TrimStatus::kConverged; }
};

// Solves one trim point: unknowns pitch, roll, 4 throttles, 2 tilts, elevator/aileron/rudder, 4 rotor speeds
// and the battery RC voltage; constraints: the six body accelerations, the four motor-speed derivatives and
// the RC-voltage derivative are zero (and left/right controls equal when symmetric); objective: least battery
// power (plus small tie-breaking terms).
TrimResult trim(const vehicle::Kp2Model& model, const TrimRequest& request);

// A sweep through transition: one trim per airspeed, each warm-started from the last converged point.
std::vector<TrimResult> trim_sweep(const vehicle::Kp2Model& model, const std::vector<double>& airspeeds_mps,
                                   const TrimRequest& base);

// The same sweep with the tilt fixed at schedule.tilt_at(V) at every point (base.tilt_rad is ignored),
// solving throttles, pitch and elevator as a flight controller's transition schedule needs them.
std::vector<TrimResult> trim_scheduled_sweep(const vehicle::Kp2Model& model,
                                             const std::vector<double>& airspeeds_mps,
                                             const TiltSchedule& schedule, const TrimRequest& base);

}  // namespace vdt::trim
