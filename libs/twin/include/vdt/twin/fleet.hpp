// The twins of flight-dynamics and the rules they live by, without the bus: operator commands checked and
// applied (a repeat of the last applied command is a duplicate), re-anchoring onto the aircraft, VTOL-phase
// changes reported, and the aerodynamic databases they fly on. The owner feeds it what arrives, calls step()
// once per control period with the time, and publishes what the FleetOutput is handed (the shape of libs/d2p's
// Bridge).
//
// AeroDB rules: the twins start once the database they should fly on is known (the one configured by id, else
// the one announced active). A new version of the database a twin flies on is taken at once on the ground and
// deferred in flight until it lands. An operator's selection swaps on the ground; in flight it is refused unless
// forced. Every swap happens between two steps, atomically, and is an Event; VehicleState names the database.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vdt/control/gains.hpp"
#include "vdt/msg/reflect.hpp"
#include "vdt/twin/command_check.hpp"
#include "vdt/twin/twin.hpp"

namespace vdt::twin {

class FleetOutput {
 public:
  virtual ~FleetOutput() = default;
  virtual void state(const msg::VehicleState& state) = 0;
  virtual void event(msg::Severity severity, const std::string& code, const std::string& text,
                     const std::string& vehicle_id, std::uint32_t related_sequence) = 0;
};

struct FleetConfig {
  std::vector<TwinConfig> vehicles;
  Envelope envelope;
  control::ControlGains gains;
  double control_rate_hz = 500.0;
  double state_rate_hz = 100.0;
  std::string aerodb_id;  // fly on this database; empty: the one announced active
};

// A database verified against its checksum, ready to fly on.
struct VerifiedAeroDb {
  std::shared_ptr<const aero::AeroDb> db;
  std::string checksum;  // "sha256:<hex>"
  std::string label() const { return db->info().id + "@" + db->info().version; }
};

class Fleet {
 public:
  Fleet(FleetConfig config, FleetOutput& output);

  // A verified database on offer (new, or a new version of one); `active`: the default for twins.
  void offer(const VerifiedAeroDb& db);
  void set_active(const std::string& db_id);
  void withdraw(const std::string& db_id);
  void select(const msg::AeroDbSelection& selection);
  void command(const msg::OperatorCommand& command);
  void reanchor(const msg::VehicleState& aircraft);
  // One control period; states go out on the state-rate grid (every state period of simulated time, the first
  // after one period), stamped `stamp_ns`: the instant the step reaches. Nothing before start.
  void step(std::int64_t stamp_ns);

  bool started() const noexcept { return !twins_.empty(); }
  // The database the twins wait for, while they have not started.
  std::string waiting_for() const;
  const Twin* twin(const std::string& id) const;
  double time_s() const noexcept { return static_cast<double>(tick_) * dt_; }

 private:
  void start_if_ready();
  void swap(Twin& twin, const VerifiedAeroDb& db, const std::string& why, std::uint32_t sequence);
  void report_vtol_change(const Twin& twin);
  void reject(const std::string& code, const std::string& vehicle, std::uint32_t sequence, const std::string& why);

  FleetConfig config_;
  FleetOutput& out_;
  double dt_, state_period_;
  std::uint64_t tick_ = 0;
  double next_state_time_;  // the first state after one state period, so every state falls on the grid
  std::uint32_t state_sequence_ = 0;
  std::map<std::string, VerifiedAeroDb> databases_;
  std::string active_id_;
  std::map<std::string, std::unique_ptr<Twin>> twins_;
  std::map<std::string, std::string> flying_on_;      // twin -> database id
  std::map<std::string, VerifiedAeroDb> deferred_;    // twin -> new version to take on landing
  std::map<std::pair<std::string, std::string>, std::pair<std::uint32_t, std::int64_t>> last_applied_;
  std::map<std::string, control::VtolState> vtol_states_;
  msg::VehicleState sample_;
};

}  // namespace vdt::twin
