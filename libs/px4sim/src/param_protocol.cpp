#include "vdt/px4sim/param_protocol.hpp"

#include <bit>
#include <cmath>

#include "vdt/mavlink/codec.hpp"
#include "vdt/mavlink/messages.hpp"

namespace vdt::px4sim {

namespace ml = vdt::mavlink;

float encode_param_value(const ParamDef& d, double value) {
  if (!d.is_integer()) return static_cast<float>(value);
  return std::bit_cast<float>(static_cast<std::int32_t>(std::llround(value)));
}

double decode_param_value(const ParamDef& d, float wire) {
  if (!d.is_integer()) return wire;
  return std::bit_cast<std::int32_t>(wire);
}

ml::ParamValue param_value_message(const Px4Params& p, std::size_t index) {
  const auto table = px4_param_table();
  const ParamDef& d = table[index];
  ml::ParamValue v;
  v.param_id = ml::make_id(d.name);
  v.param_type = d.type;
  v.param_value = encode_param_value(d, d.get(p));
  v.param_count = static_cast<std::uint16_t>(table.size());
  v.param_index = static_cast<std::uint16_t>(index);
  return v;
}

void ParamProtocol::refuse(std::string text, ml::Sender& sender, std::vector<ml::Frame>& out) {
  ++counters_.sets_refused;
  ml::Statustext t;
  t.severity = ml::MavSeverity::error;
  t.set_text(text);
  out.push_back(sender.encode(t));
}

bool ParamProtocol::handle(const ml::Frame& f, ml::Sender& sender, std::vector<ml::Frame>& out) {
  const auto table = px4_param_table();
  auto index_of = [&](std::string_view name) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < table.size(); ++i) {
      if (table[i].name == name) return i;
    }
    return std::nullopt;
  };
  const Px4Params& params = commander_.params();
  if (auto l = ml::decode<ml::ParamRequestList>(f)) {
    if (!addressed_to(params, l->target_system, l->target_component)) return true;
    ++counters_.lists;
    for (std::size_t i = 0; i < table.size(); ++i) out.push_back(sender.encode(param_value_message(commander_.params(), i)));
    return true;
  }
  if (auto r = ml::decode<ml::ParamRequestRead>(f)) {
    if (!addressed_to(params, r->target_system, r->target_component)) return true;
    ++counters_.reads;
    std::optional<std::size_t> i;
    if (r->param_index >= 0) {
      if (static_cast<std::size_t>(r->param_index) < table.size()) i = static_cast<std::size_t>(r->param_index);
    } else {
      i = index_of(ml::id_view(r->param_id));
    }
    if (i) {
      out.push_back(sender.encode(param_value_message(commander_.params(), *i)));
    } else {
      ml::Statustext t;  // PX4 answers nothing for a parameter it does not have, and says so
      t.severity = ml::MavSeverity::error;
      t.set_text(r->param_index >= 0 ? "unknown param index: " + std::to_string(r->param_index)
                                     : "unknown param: " + std::string(ml::id_view(r->param_id)));
      out.push_back(sender.encode(t));
    }
    return true;
  }
  if (auto s = ml::decode<ml::ParamSet>(f)) {
    if (!addressed_to(params, s->target_system, s->target_component)) return true;
    const std::string name(ml::id_view(s->param_id));
    const auto i = index_of(name);
    if (!i) {
      refuse("unknown param: " + name, sender, out);
      return true;
    }
    const ParamDef& d = table[*i];
    std::string why;
    double value = 0.0;
    if (s->param_type != d.type) {
      why = "type " + std::to_string(static_cast<int>(s->param_type)) + " but the parameter is " +
            std::to_string(static_cast<int>(d.type));
    } else {
      value = decode_param_value(d, s->param_value);
      why = d.refusal(value);
    }
    if (why.empty() && d.reboot_required && value != d.get(commander_.params())) {
      why = "takes effect only at the next start (set it in the configuration file)";
    }
    if (why.empty()) {
      Px4Params next = commander_.params();
      d.set(next, value);
      if (commander_.set_params(next)) {
        ++counters_.sets_accepted;
      } else {
        why = "inconsistent with the other parameters";
      }
    }
    if (!why.empty()) refuse(name + ": " + why, sender, out);
    out.push_back(sender.encode(param_value_message(commander_.params(), *i)));
    return true;
  }
  return false;
}

}  // namespace vdt::px4sim
