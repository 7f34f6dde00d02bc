// systemd's notification protocol (sd_notify(3)) without libsystemd: a datagram to $NOTIFY_SOCKET. Under
// Type=notify the unit is started once the service says READY=1; with WatchdogSec= it must say WATCHDOG=1
// within that interval or systemd kills and (Restart=on-failure) restarts it. Outside systemd
// (no NOTIFY_SOCKET) every call does nothing.
#pragma once

#include <chrono>
#include <optional>
#include <string>

namespace vdt::runtime {

// Sends `state` (e.g. "READY=1", "WATCHDOG=1", "STOPPING=1", "STATUS=..."); false if not under systemd or
// the send failed.
bool systemd_notify(const std::string& state);
// The watchdog interval systemd asks for (WATCHDOG_USEC, for this pid), if any.
std::optional<std::chrono::microseconds> systemd_watchdog_interval();

}  // namespace vdt::runtime
