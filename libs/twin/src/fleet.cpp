#include "vdt/twin/fleet.hpp"

#include <algorithm>
#include <cctype>

namespace vdt::twin {

Fleet::Fleet(FleetConfig config, FleetOutput& output)
    : config_(std::move(config)), out_(output), dt_(1.0 / config_.control_rate_hz),
      state_period_(1.0 / config_.state_rate_hz),
      next_state_time_(state_period_) {}

std::string Fleet::waiting_for() const {
  if (started()) return "";
  if (!config_.aerodb_id.empty()) return config_.aerodb_id;
  return active_id_.empty() ? "the active database from aerodb-service" : active_id_;
}

void Fleet::offer(const VerifiedAeroDb& db) {
  const std::string id = db.db->info().id;
  const auto previous = databases_.find(id);
  const bool changed = previous == databases_.end() || previous->second.checksum != db.checksum;
  databases_[id] = db;
  if (!started()) return start_if_ready();
  if (!changed) return;
  for (auto& [name, twin] : twins_) {
    if (flying_on_[name] != id) continue;
    if (twin->on_ground()) {
      swap(*twin, db, "a new version on offer", 0);
    } else {
      deferred_[name] = db;
      out_.event(msg::SEVERITY_NOTICE, "aerodb.update_deferred",
                 "new version " + db.label() + " (" + db.checksum + ") taken when the twin has landed", name, 0);
    }
  }
}

void Fleet::set_active(const std::string& db_id) {
  active_id_ = db_id;
  start_if_ready();
}

void Fleet::withdraw(const std::string& db_id) {
  // Twins keep flying on what they hold (it was verified); it is only no longer offered for selection.
  databases_.erase(db_id);
}

void Fleet::start_if_ready() {
  if (started()) return;
  const std::string wanted = config_.aerodb_id.empty() ? active_id_ : config_.aerodb_id;
  const auto it = databases_.find(wanted);
  if (wanted.empty() || it == databases_.end()) return;
  for (const auto& v : config_.vehicles) {
    twins_.emplace(v.id, std::make_unique<Twin>(v, it->second.db, config_.gains, it->second.label()));
    flying_on_[v.id] = wanted;
    out_.event(msg::SEVERITY_INFO, "twin.started", "flying on " + it->second.label() + " (" + it->second.checksum + ")",
               v.id, 0);
  }
}

void Fleet::swap(Twin& twin, const VerifiedAeroDb& db, const std::string& why, std::uint32_t sequence) {
  const std::string from = twin.aerodb_version();
  const bool ground = twin.on_ground();
  twin.swap_aerodb(db.db, db.label());
  flying_on_[twin.id()] = db.db->info().id;
  deferred_.erase(twin.id());
  out_.event(msg::SEVERITY_NOTICE, "aerodb.swapped",
             from + " -> " + db.label() + " (" + db.checksum + "), " + why +
                 (ground ? "; on the ground, resting state solved again" : "; in flight, forced"),
             twin.id(), sequence);
}

void Fleet::reject(const std::string& code, const std::string& vehicle, std::uint32_t sequence, const std::string& why) {
  out_.event(msg::SEVERITY_WARNING, code, why, vehicle, sequence);
}

void Fleet::select(const msg::AeroDbSelection& s) {
  const std::string vehicle = s.vehicle_id().c_str();
  const std::string id = s.db_id().c_str();
  const auto db = databases_.find(id);
  if (db == databases_.end()) return reject("aerodb.selection_rejected", vehicle, s.sequence_number(), "database '" + id + "' is not on offer");
  if (!started()) return reject("aerodb.selection_rejected", vehicle, s.sequence_number(), "the twins have not started");
  std::vector<Twin*> targets;
  if (vehicle == "*") {
    for (auto& [name, t] : twins_) targets.push_back(t.get());
  } else if (auto it = twins_.find(vehicle); it != twins_.end()) {
    targets.push_back(it->second.get());
  } else {
    return reject("aerodb.selection_rejected", vehicle, s.sequence_number(), "no twin named '" + vehicle + "'");
  }
  for (Twin* t : targets) {
    if (!t->on_ground() && !s.force()) {
      reject("aerodb.selection_rejected", t->id(), s.sequence_number(),
             "swap to " + db->second.label() + " refused in flight: land first, or ask with force");
      continue;
    }
    swap(*t, db->second, "selected by " + std::string(s.operator_id().c_str()), s.sequence_number());
  }
}

void Fleet::command(const msg::OperatorCommand& c) {
  const std::string vehicle = c.vehicle_id().c_str();
  auto it = twins_.find(vehicle);
  if (it == twins_.end())
    return reject("command.rejected", vehicle, c.sequence_number(),
                  started() ? "no twin named '" + vehicle + "'" : "the twins have not started: waiting for " + waiting_for());
  const auto key = std::make_pair(vehicle, std::string(c.operator_id().c_str()));
  // A repeat of the last applied command is a duplicate; a lower sequence is an operator tool restarted.
  if (auto last = last_applied_.find(key);
      last != last_applied_.end() && last->second == std::make_pair(c.sequence_number(), c.stamp_ns()))
    return reject("command.rejected", vehicle, c.sequence_number(),
                  "duplicate of command " + std::to_string(c.sequence_number()) + " already applied");
  if (auto why = check_command(c, config_.envelope)) return reject("command.rejected", vehicle, c.sequence_number(), *why);
  if (auto why = it->second->apply(c)) return reject("command.rejected", vehicle, c.sequence_number(), *why);
  last_applied_[key] = {c.sequence_number(), c.stamp_ns()};
  out_.event(msg::SEVERITY_INFO, "command.accepted", std::string(msg::reflect::enum_name(c.kind())), vehicle,
             c.sequence_number());
}

void Fleet::reanchor(const msg::VehicleState& a) {
  if (auto it = twins_.find(a.vehicle_id().c_str()); it != twins_.end()) {
    it->second->reanchor(a);
    out_.event(msg::SEVERITY_NOTICE, "twin.reanchored", "twin moved onto the aircraft's state", it->first, 0);
  }
}

// Every VTOL phase change is an Event, the end of a back transition with why it ended (slow enough, or the
// VT_B_TRANS_DUR timeout): the flight-test question after every transition.
void Fleet::report_vtol_change(const Twin& twin) {
  const auto& st = twin.autopilot();
  auto [it, fresh] = vtol_states_.try_emplace(twin.id(), st.vtol_state);
  if (fresh || it->second == st.vtol_state) return;
  std::string text = std::string(control::name(it->second)) + " -> " + std::string(control::name(st.vtol_state));
  if (it->second == control::VtolState::kTransitionToMc && st.vtol_state == control::VtolState::kMultirotor)
    text += ": back transition ended on " + std::string(control::name(st.back_transition_end)) + " after " +
            std::to_string(st.back_transition_s) + " s";
  std::string code = "vtol." + std::string(control::name(st.vtol_state));
  std::transform(code.begin(), code.end(), code.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  out_.event(msg::SEVERITY_INFO, code, text, twin.id(), 0);
  it->second = st.vtol_state;
}

void Fleet::step(std::int64_t stamp_ns) {
  if (!started()) return;
  for (auto& [id, twin] : twins_) {
    twin->step(dt_);
    report_vtol_change(*twin);
    if (auto d = deferred_.find(id); d != deferred_.end() && twin->on_ground()) {
      const VerifiedAeroDb db = d->second;
      swap(*twin, db, "the new version deferred until landing", 0);
    }
  }
  ++tick_;
  // Publish on the state clock, not every n-th step, so 100 Hz stays 100 Hz whatever the control rate.
  if (static_cast<double>(tick_) * dt_ + 1e-9 >= next_state_time_) {
    next_state_time_ += state_period_;
    ++state_sequence_;
    for (auto& [id, twin] : twins_) {
      twin->fill(sample_, stamp_ns, state_sequence_);
      out_.state(sample_);
    }
  }
}

const Twin* Fleet::twin(const std::string& id) const {
  const auto it = twins_.find(id);
  return it == twins_.end() ? nullptr : it->second.get();
}

}  // namespace vdt::twin
