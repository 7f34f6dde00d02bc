#include "vdt/propulsion/ruddervator_mixer.hpp"

#include <algorithm>
#include <cmath>

#include "validation.hpp"

namespace vdt::propulsion {
namespace {

void checkRange(const SurfaceRange& r, const char* name) {
  detail::requireFinite(std::string(name) + ".min_rad", r.min_rad);
  detail::requireFinite(std::string(name) + ".max_rad", r.max_rad);
  // Zero must be reachable: neutral surfaces are the trim reference of the AeroDB.
  if (!(r.min_rad < 0.0 && r.max_rad > 0.0)) {
    throw ParameterError(std::string(name) + ".max_rad", r.max_rad,
                         "range must contain 0 strictly (min " + std::to_string(r.min_rad) + ")");
  }
}

}  // namespace

RuddervatorMixer::RuddervatorMixer(const SurfaceRange& range, double rudder_sign)
    : range_(range), rudder_sign_(rudder_sign) {
  checkRange(range_, "ruddervator_range");
  if (rudder_sign_ != 1.0 && rudder_sign_ != -1.0) {
    throw ParameterError("ruddervator_rudder_sign", rudder_sign_, "must be +1 or -1");
  }
}

MixResult RuddervatorMixer::mix(const ElevatorRudder& command) const {
  MixResult m;
  const double e = std::clamp(command.elevator_rad, range_.min_rad, range_.max_rad);
  const double r_max = std::min(range_.max_rad - e, e - range_.min_rad);
  const double r = std::clamp(command.rudder_rad, -r_max, r_max);
  m.elevator_saturated = e != command.elevator_rad;
  m.rudder_saturated = r != command.rudder_rad;
  m.surfaces.left_rad = e + rudder_sign_ * r;
  m.surfaces.right_rad = e - rudder_sign_ * r;
  m.achieved = {e, r};
  return m;
}

ElevatorRudder RuddervatorMixer::unmix(const RuddervatorPair& s) const {
  return {0.5 * (s.left_rad + s.right_rad), rudder_sign_ * 0.5 * (s.left_rad - s.right_rad)};
}

AileronMixer::AileronMixer(const SurfaceRange& range) : limit_(0.0) {
  checkRange(range, "aileron_range");
  limit_ = std::min(range.max_rad, -range.min_rad);
}

AileronMix AileronMixer::mix(double aileron) const {
  AileronMix m;
  m.achieved_rad = std::clamp(aileron, -limit_, limit_);
  m.saturated = m.achieved_rad != aileron;
  m.surfaces = {-m.achieved_rad, m.achieved_rad};  // {left, right}: delta_a > 0 puts the right TE down
  return m;
}

}  // namespace vdt::propulsion
