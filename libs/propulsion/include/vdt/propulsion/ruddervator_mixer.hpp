#pragma once
// Mixing between equivalent elevator/rudder/aileron deflections (what the AeroDB consumes) and the
// individual surfaces (what the servos drive).
//
// Sign conventions (each physical surface: positive = trailing edge down, along its own hinge):
//   elevator  delta_e > 0: both ruddervators TE down -> nose-down pitching moment (Cm_de < 0)
//   rudder    delta_r > 0: nose-left yawing moment (Cn_dr < 0); on an upright V the left
//                          ruddervator goes TE down and the right TE up (rudder_sign = +1)
//   aileron   delta_a > 0: right aileron TE down, left TE up -> left-wing-down rolling moment
//                          (Cl_da < 0): delta_a = (right - left) / 2, docs/AERODB.md's definition and
//                          VehicleState.actuators.aileron_rad's. This mixer is the one place that maps the
//                          equivalent onto the two surfaces; the AeroDB, the controller (cl_delta_a < 0) and
//                          the bus all use the equivalent as defined here.

namespace vdt::propulsion {

struct SurfaceRange {
  double min_rad = -0.4363323129985824;  // -25 deg
  double max_rad = 0.4363323129985824;   // +25 deg
};

struct RuddervatorPair {
  double left_rad = 0.0;
  double right_rad = 0.0;
};

struct ElevatorRudder {
  double elevator_rad = 0.0;
  double rudder_rad = 0.0;
};

struct MixResult {
  RuddervatorPair surfaces{};
  ElevatorRudder achieved{};  // equivalent of the surfaces actually commanded
  bool elevator_saturated = false;
  bool rudder_saturated = false;
};

class RuddervatorMixer {
 public:
  // rudder_sign: +1 for an upright V (left surface TE down yaws nose-left), -1 for an inverted V.
  RuddervatorMixer(const SurfaceRange& range, double rudder_sign);

  // Saturation priority: pitch first. The elevator is clipped to the surface range, then the
  // rudder is limited to the travel both surfaces still have around that elevator position, so
  // the achieved elevator is never traded for yaw.
  MixResult mix(const ElevatorRudder& command) const;
  ElevatorRudder unmix(const RuddervatorPair& surfaces) const;

 private:
  SurfaceRange range_;
  double rudder_sign_;
};

struct AileronPair {
  double left_rad = 0.0;
  double right_rad = 0.0;
};

struct AileronMix {
  AileronPair surfaces{};
  double achieved_rad = 0.0;
  bool saturated = false;
};

// Antisymmetric ailerons; the command is clipped to the travel both surfaces have, so the roll
// mix never turns into a symmetric (pitch/lift) component.
class AileronMixer {
 public:
  explicit AileronMixer(const SurfaceRange& range);
  AileronMix mix(double aileron_rad) const;
  double unmix(const AileronPair& surfaces) const { return 0.5 * (surfaces.right_rad - surfaces.left_rad); }

 private:
  double limit_;
};

}  // namespace vdt::propulsion
