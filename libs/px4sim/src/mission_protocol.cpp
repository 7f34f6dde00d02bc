#include "vdt/px4sim/mission_protocol.hpp"

#include "vdt/mavlink/codec.hpp"
#include "vdt/mavlink/messages.hpp"

namespace vdt::px4sim {

namespace ml = vdt::mavlink;
using ml::MavMissionResult;
using ml::MavMissionType;

ml::MissionCurrent mission_current_message(const Commander& c) {
  ml::MissionCurrent m;
  const auto n = c.mission().size();
  m.seq = c.mission_current();
  m.total = n == 0 ? UINT16_MAX : static_cast<std::uint16_t>(n);
  m.mission_state = static_cast<std::uint8_t>(c.mission_state());
  m.mission_mode = c.nav_state() == NavState::kMission ? 1 : 2;  // MISSION_MODE: 1 in mission, 2 suspended
  return m;
}

void MissionProtocol::ack(std::uint8_t sysid, std::uint8_t compid, MavMissionResult r, MavMissionType type,
                          ml::Sender& sender, std::vector<ml::Frame>& out) {
  ml::MissionAck a;
  a.target_system = sysid;
  a.target_component = compid;
  a.type = r;
  a.mission_type = type;
  out.push_back(sender.encode(a));
}

void MissionProtocol::request_next(double now_s, ml::Sender& sender, std::vector<ml::Frame>& out) {
  ml::MissionRequestInt r;
  r.target_system = upload_->sysid;
  r.target_component = upload_->compid;
  r.seq = static_cast<std::uint16_t>(upload_->items.size());
  r.mission_type = MavMissionType::mission;
  upload_->requested_s = now_s;
  ++upload_->attempts;
  out.push_back(sender.encode(r));
}

void MissionProtocol::tick(double now_s, ml::Sender& sender, std::vector<ml::Frame>& out) {
  if (!upload_ || now_s - upload_->requested_s < kRetryS) return;
  if (upload_->attempts >= kAttempts) {
    ack(upload_->sysid, upload_->compid, MavMissionResult::operation_cancelled, MavMissionType::mission, sender, out);
    ++counters_.uploads_failed;
    upload_.reset();
    return;
  }
  request_next(now_s, sender, out);
}

bool MissionProtocol::handle(const ml::Frame& f, double now_s, ml::Sender& sender, std::vector<ml::Frame>& out) {
  const std::uint8_t sys = f.sysid(), comp = f.compid();
  if (auto c = ml::decode<ml::MissionCount>(f)) {
    if (!addressed_to(commander_.params(), c->target_system, c->target_component)) return true;
    if (c->mission_type != MavMissionType::mission) {
      ack(sys, comp, MavMissionResult::unsupported, c->mission_type, sender, out);
      return true;
    }
    if (c->count > kMaxMissionItems) {
      ack(sys, comp, MavMissionResult::no_space, c->mission_type, sender, out);
      return true;
    }
    if (c->count == 0) {
      commander_.store_mission({});
      ++counters_.uploads;
      ack(sys, comp, MavMissionResult::accepted, c->mission_type, sender, out);
      return true;
    }
    upload_ = Upload{sys, comp, c->count, {}, now_s, 0};
    upload_->items.reserve(c->count);
    request_next(now_s, sender, out);
    return true;
  }
  if (auto item = ml::decode<ml::MissionItemInt>(f)) {
    if (!addressed_to(commander_.params(), item->target_system, item->target_component)) return true;
    if (item->mission_type != MavMissionType::mission) {
      ack(sys, comp, MavMissionResult::unsupported, item->mission_type, sender, out);
      return true;
    }
    if (!upload_ || sys != upload_->sysid || comp != upload_->compid) {
      return true;  // not part of a transfer this link runs: PX4 ignores it
    }
    if (item->seq != upload_->items.size()) {
      // A repeat of an item already stored (our request crossed the item) or a jump: ask again for the one
      // we want, as PX4 does; only the expected one is stored.
      if (item->seq > upload_->items.size()) {
        ack(sys, comp, MavMissionResult::invalid_sequence, MavMissionType::mission, sender, out);
        ++counters_.uploads_failed;
        upload_.reset();
      }
      return true;
    }
    if (const MavMissionResult problem = mission_item_problem(*item); problem != MavMissionResult::accepted) {
      ack(sys, comp, problem, MavMissionType::mission, sender, out);
      ++counters_.uploads_failed;
      upload_.reset();
      return true;
    }
    upload_->items.push_back(*item);
    upload_->attempts = 0;
    if (upload_->items.size() < upload_->count) {
      request_next(now_s, sender, out);
      return true;
    }
    for (std::size_t i = 0; i < upload_->items.size(); ++i) upload_->items[i].current = 0;
    commander_.store_mission(std::move(upload_->items));
    upload_.reset();
    ++counters_.uploads;
    ack(sys, comp, MavMissionResult::accepted, MavMissionType::mission, sender, out);
    out.push_back(sender.encode(mission_current_message(commander_)));
    return true;
  }
  if (auto l = ml::decode<ml::MissionRequestList>(f)) {
    if (!addressed_to(commander_.params(), l->target_system, l->target_component)) return true;
    ml::MissionCount c;
    c.target_system = sys;
    c.target_component = comp;
    c.mission_type = l->mission_type;
    c.count = l->mission_type == MavMissionType::mission ? static_cast<std::uint16_t>(commander_.mission().size()) : 0;
    ++counters_.downloads;
    out.push_back(sender.encode(c));
    return true;
  }
  if (auto r = ml::decode<ml::MissionRequestInt>(f)) {
    if (!addressed_to(commander_.params(), r->target_system, r->target_component)) return true;
    const auto& m = commander_.mission();
    if (r->mission_type != MavMissionType::mission || r->seq >= m.size()) {
      ack(sys, comp, MavMissionResult::invalid_sequence, r->mission_type, sender, out);
      return true;
    }
    ml::MissionItemInt item = m[r->seq];
    item.target_system = sys;
    item.target_component = comp;
    item.current = r->seq == commander_.mission_current() ? 1 : 0;
    item.mission_type = MavMissionType::mission;
    out.push_back(sender.encode(item));
    return true;
  }
  if (auto a = ml::decode<ml::MissionAck>(f)) {
    if (!addressed_to(commander_.params(), a->target_system, a->target_component)) return true;
    return true;  // the end of a download (or a ground station's refusal): nothing to keep
  }
  if (auto clr = ml::decode<ml::MissionClearAll>(f)) {
    if (!addressed_to(commander_.params(), clr->target_system, clr->target_component)) return true;
    if (clr->mission_type == MavMissionType::mission || clr->mission_type == MavMissionType::all) {
      commander_.store_mission({});
      upload_.reset();
      ++counters_.clears;
    }
    ack(sys, comp, MavMissionResult::accepted, clr->mission_type, sender, out);
    out.push_back(sender.encode(mission_current_message(commander_)));
    return true;
  }
  if (auto sc = ml::decode<ml::MissionSetCurrent>(f)) {
    if (!addressed_to(commander_.params(), sc->target_system, sc->target_component)) return true;
    if (!commander_.set_mission_current(sc->seq)) {
      ml::Statustext t;
      t.severity = ml::MavSeverity::error;
      t.set_text("Mission set current: no item " + std::to_string(sc->seq));
      out.push_back(sender.encode(t));
    }
    out.push_back(sender.encode(mission_current_message(commander_)));
    return true;
  }
  return false;
}

}  // namespace vdt::px4sim
