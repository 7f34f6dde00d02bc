#include "vdt/d2p/command_client.hpp"

#include <sstream>

namespace vdt::d2p {

void CommandPolicy::validate() const {
  if (retry_interval <= std::chrono::nanoseconds::zero()) {
    throw D2pError("command retry interval " + std::to_string(retry_interval.count()) + " ns: must be > 0");
  }
  if (max_attempts < 1 || max_attempts > 256) {
    // The confirmation counter is a uint8: 256 attempts use 0..255.
    throw D2pError("command max_attempts " + std::to_string(max_attempts) + ": must lie in 1..256");
  }
}

std::string to_string(CommandResult r) {
  switch (r) {
    case CommandResult::accepted: return "accepted";
    case CommandResult::rejected: return "rejected";
    case CommandResult::timed_out: return "timed_out";
    case CommandResult::superseded: return "superseded";
  }
  return "unknown";
}

CommandClient::CommandClient(CommandPolicy policy, std::uint8_t own_system, std::uint8_t own_component)
    : policy_(policy), own_system_(own_system), own_component_(own_component) {
  policy_.validate();
}

void CommandClient::submit(const mavlink::CommandLong& command) {
  if (pending_) finish(CommandResult::superseded, mavlink::MavResult::cancelled);
  pending_ = Pending{command, 0, SteadyClock::time_point::min()};
}

std::optional<mavlink::MavCmd> CommandClient::pending_command() const noexcept {
  if (!pending_) return std::nullopt;
  return pending_->command.command;
}

std::optional<mavlink::CommandLong> CommandClient::due(SteadyClock::time_point now) {
  if (!pending_ || now < pending_->next_send) return std::nullopt;
  if (pending_->in_progress) {
    finish(CommandResult::timed_out, mavlink::MavResult::in_progress);
    return std::nullopt;
  }
  if (pending_->attempts >= policy_.max_attempts) {
    finish(CommandResult::timed_out, mavlink::MavResult::failed);
    return std::nullopt;
  }
  mavlink::CommandLong c = pending_->command;
  c.confirmation = static_cast<std::uint8_t>(pending_->attempts);
  ++pending_->attempts;
  pending_->next_send = now + policy_.retry_interval;
  ++sent_;
  return c;
}

void CommandClient::on_ack(const mavlink::CommandAck& ack, SteadyClock::time_point now) {
  if (!pending_ || ack.command != pending_->command.command) return;
  if (ack.target_system != 0 && ack.target_system != own_system_) return;
  if (ack.target_component != 0 && ack.target_component != own_component_) return;
  if (pending_->attempts == 0) return;  // an answer to something we have not sent yet
  if (ack.result == mavlink::MavResult::in_progress) {
    // The autopilot is working on it: a resend would restart the work, so wait for the final answer instead.
    pending_->in_progress = true;
    pending_->next_send = now + policy_.retry_interval * policy_.max_attempts;
    return;
  }
  finish(ack.result == mavlink::MavResult::accepted ? CommandResult::accepted : CommandResult::rejected, ack.result);
}

std::optional<CommandOutcome> CommandClient::take_outcome() {
  auto o = outcome_;
  outcome_.reset();
  return o;
}

void CommandClient::finish(CommandResult result, mavlink::MavResult ack_result) {
  outcome_ = CommandOutcome{pending_->command.command, result, ack_result, pending_->attempts};
  pending_.reset();
}

}  // namespace vdt::d2p
