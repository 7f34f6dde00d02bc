// vdt signing: MAVLink 2 signing keys for the aircraft (docs/MAVLINK.md "Signing"):
//   vdt signing keygen FILE [--force]      a new random key: 64 hex digits, mode 600 (refuses to overwrite)
//   vdt signing provision --key FILE --to ADDR:PORT [--sysid 1] [--compid 1] [--timeout S] [--disable]
//       sends SETUP_SIGNING with the key to the aircraft's trusted link (PX4: USB; vehicle-sim: its GCS link
//       with signing.trusted_link: gcs), then waits until the aircraft sends a frame signed with that key (the
//       proof it took it). --disable sends the all-zero key, which turns signing off.
// The key never appears on the terminal or in a log.
#include <array>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "vdt/app/program.hpp"
#include "vdt/mavlink/error.hpp"
#include "vdt/mavlink/key_file.hpp"
#include "vdt/mavlink/messages.hpp"
#include "vdt/mavlink/parser.hpp"
#include "vdt/mavlink/sender.hpp"
#include "vdt/mavlink_router/address.hpp"
#include "vdt/mavlink_router/udp_link.hpp"

namespace vdt::cli {
namespace {

namespace ml = vdt::mavlink;
namespace mr = vdt::mavlink_router;
using Clock = std::chrono::steady_clock;

struct SigningOptions {
  std::string file;
  bool force = false;
  std::string to;
  int sysid = 1, compid = 1, own_sysid = 255, own_compid = 190;
  double timeout_s = 5.0;
  bool disable = false, allow_remote = false;
};

int keygen(const SigningOptions& o) {
  const std::filesystem::path file(o.file);
  if (std::filesystem::exists(file) && !o.force) {
    std::cerr << "vdt signing keygen: " << file.string() << " exists (--force replaces it; the aircraft and the gateway "
                 "then need the new key)\n";
    return app::kExitUsage;
  }
  ml::write_key_file(file, ml::random_key());
  std::cout << file.string() << ": new signing key (mode 600)\n";
  return app::kExitOk;
}

std::optional<mr::Ipv4Address> target(const SigningOptions& o) {
  const auto colon = o.to.rfind(':');
  if (colon == std::string::npos) return std::nullopt;
  int port = 0;
  try {
    port = std::stoi(o.to.substr(colon + 1));
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (port < 1 || port > 65535) return std::nullopt;
  return mr::parse_ipv4(o.to.substr(0, colon), static_cast<std::uint16_t>(port));
}

int provision(const SigningOptions& o, Shared& shared) {
  const auto to = target(o);
  if (!to) {
    std::cerr << "vdt signing provision: --to " << o.to << ": expected ADDRESS:PORT (dotted IPv4)\n";
    return app::kExitUsage;
  }
  if (!to->is_loopback() && !o.allow_remote) {
    std::cerr << "vdt signing provision: --to " << o.to
              << " is not a loopback address; add --allow-remote to provision an aircraft on another host\n";
    return app::kExitUsage;
  }
  const std::array<std::uint8_t, ml::SigningKey::kSize> zero{};
  const ml::SigningKey key = o.disable ? ml::SigningKey(zero) : ml::read_key_file(o.file);
  ml::SetupSigning setup;
  setup.target_system = static_cast<std::uint8_t>(o.sysid);
  setup.target_component = static_cast<std::uint8_t>(o.compid);
  std::copy(key.bytes().begin(), key.bytes().end(), setup.secret_key.begin());
  setup.initial_timestamp = ml::signing_timestamp_from_unix_us(ml::system_unix_us());
  // Sent unsigned: the trusted link is trusted by being the cable, and the aircraft may have no key yet.
  ml::Sender sender(static_cast<std::uint8_t>(o.own_sysid), static_cast<std::uint8_t>(o.own_compid));
  const ml::Frame frame = sender.encode(setup);
  setup.secret_key.fill(0);
  mr::EndpointConfig link_config;
  link_config.name = "trusted link";
  link_config.mode = mr::EndpointMode::client;
  link_config.address = *to;
  link_config.allow_remote = o.allow_remote;
  mr::UdpLink link(link_config);  // hears only the aircraft's address

  ml::ParserConfig cfg;
  cfg.deliver_unknown = false;
  ml::StreamParser parser(cfg);
  std::vector<std::uint8_t> buffer(65536);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeout_s));
  auto next_send = Clock::now();
  int sent = 0;
  std::string said;
  while (Clock::now() < deadline && !shared.stop.stop_requested()) {
    if (Clock::now() >= next_send) {  // resent each second: UDP may lose it, and provisioning twice is harmless
      if (link.send(frame) == mr::SendOutcome::sent) ++sent;
      next_send = Clock::now() + std::chrono::seconds(1);
    }
    if (!link.wait_readable(std::chrono::milliseconds(50))) continue;
    for (;;) {
      const mr::LinkReceive r = link.receive(buffer, Clock::now());
      if (!r.taken) break;
      if (r.status != mr::LinkReceive::Status::admitted) continue;
      bool done = false;
      parser.feed_datagram(r.datagram.bytes, [&](const ml::Frame& f) {
        if (f.sysid() != o.sysid) return;
        if (auto t = ml::decode<ml::Statustext>(f)) said = std::string(t->text.data(), ::strnlen(t->text.data(), t->text.size()));
        // Proof: a frame signed with the new key (or, after --disable, an unsigned one after the answer).
        if (o.disable ? (!f.is_signed() && said == "Signing disabled") : (f.is_signed() && ml::signature_matches(key, f))) {
          done = true;
        }
      });
      if (done) {
        std::cout << "vdt signing provision: system " << o.sysid << " at " << mr::to_string(*to)
                  << (o.disable ? " turned signing off" : " took the key and signs with it")
                  << (said.empty() ? "" : " (\"" + said + "\")") << "\n";
        return app::kExitOk;
      }
    }
  }
  std::cerr << "vdt signing provision: no " << (o.disable ? "confirmation" : "frame signed with the key") << " from system "
            << o.sysid << " at " << mr::to_string(*to) << " within " << o.timeout_s << " s (" << sent
            << " SETUP_SIGNING sent" << (said.empty() ? "" : "; it said \"" + said + "\"")
            << "). Is that its trusted link (PX4: USB; vehicle-sim: signing.trusted_link)?\n";
  return kExitTimeout;
}

}  // namespace

void register_signing(CLI::App& root, Shared& shared) {
  auto* cmd = root.add_subcommand("signing", "MAVLink 2 signing keys: make one, provision an aircraft with it");
  cmd->require_subcommand(1);
  auto o = std::make_shared<SigningOptions>();
  auto* gen = cmd->add_subcommand("keygen", "write a new random key (64 hex digits, mode 600)");
  gen->add_option("file", o->file, "the key file")->required();
  gen->add_flag("--force", o->force, "replace an existing file");
  gen->callback([o, &shared] { shared.exit_code = keygen(*o); });
  auto* prov = cmd->add_subcommand("provision", "send SETUP_SIGNING over the aircraft's trusted link and check it took the key");
  auto* key = prov->add_option("--key", o->file, "the key file (mode 600)");
  auto* off = prov->add_flag("--disable", o->disable, "send the all-zero key: the aircraft stops signing");
  key->excludes(off);
  prov->add_option("--to", o->to, "the trusted link, ADDRESS:PORT")->required();
  prov->add_option("--sysid", o->sysid, "the aircraft's MAV_SYS_ID")->check(CLI::Range(1, 255))->capture_default_str();
  prov->add_option("--compid", o->compid, "the autopilot's component id")->check(CLI::Range(1, 255))->capture_default_str();
  prov->add_option("--timeout", o->timeout_s, "seconds to wait for the proof")->check(CLI::Range(0.1, 600.0))->capture_default_str();
  prov->add_flag("--allow-remote", o->allow_remote, "allow an address other than 127.0.0.0/8");
  prov->callback([o, &shared] {
    if (!o->disable && o->file.empty()) {
      std::cerr << "vdt signing provision: --key FILE or --disable is required\n";
      shared.exit_code = app::kExitUsage;
      return;
    }
    shared.exit_code = provision(*o, shared);
  });
}

}  // namespace vdt::cli
