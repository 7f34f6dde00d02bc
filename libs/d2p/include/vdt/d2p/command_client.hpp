#pragma once

// COMMAND_LONG with COMMAND_ACK handling, one command in flight (PX4 answers one command at a time). An
// unanswered command is resent every retry interval with the confirmation counter incremented (0 first, 1 on
// the first retry, ...), as MAVLink's command protocol asks; after the last attempt it times out. IN_PROGRESS
// answers restart the wait without a resend. A new command replaces one still in flight (superseded).

#include <chrono>
#include <cstdint>
#include <optional>

#include "vdt/d2p/types.hpp"
#include "vdt/mavlink/messages_command.hpp"

namespace vdt::d2p {

struct CommandPolicy {
  std::chrono::nanoseconds retry_interval = std::chrono::milliseconds(500);
  int max_attempts = 5;

  void validate() const;  // throws D2pError
};

enum class CommandResult : std::uint8_t { accepted, rejected, timed_out, superseded };

struct CommandOutcome {
  mavlink::MavCmd command{};
  CommandResult result = CommandResult::timed_out;
  mavlink::MavResult ack_result = mavlink::MavResult::accepted;  // meaningful for accepted / rejected
  int attempts = 0;
};

std::string to_string(CommandResult r);

class CommandClient {
 public:
  // own_system/own_component: an ACK addressed to another system (target fields set and not ours) is ignored.
  CommandClient(CommandPolicy policy, std::uint8_t own_system, std::uint8_t own_component);

  // Queues `command` for immediate sending; a command still in flight is superseded.
  void submit(const mavlink::CommandLong& command);
  // The COMMAND_LONG to transmit at `now` (the first attempt or a retry), or nullopt.
  std::optional<mavlink::CommandLong> due(SteadyClock::time_point now);
  void on_ack(const mavlink::CommandAck& ack, SteadyClock::time_point now);
  // The outcome of a finished command, once.
  std::optional<CommandOutcome> take_outcome();

  [[nodiscard]] bool busy() const noexcept { return pending_.has_value(); }
  [[nodiscard]] std::optional<mavlink::MavCmd> pending_command() const noexcept;
  [[nodiscard]] std::uint64_t sent() const noexcept { return sent_; }

 private:
  struct Pending {
    mavlink::CommandLong command;
    int attempts = 0;  // sent so far
    SteadyClock::time_point next_send{};
    bool in_progress = false;
  };
  void finish(CommandResult result, mavlink::MavResult ack_result);

  CommandPolicy policy_;
  std::uint8_t own_system_;
  std::uint8_t own_component_;
  std::optional<Pending> pending_;
  std::optional<CommandOutcome> outcome_;
  std::uint64_t sent_ = 0;
};

}  // namespace vdt::d2p
