// Frames per second through vdt::mavlink encode (Sender) and decode (StreamParser + typed decode) for
// SET_POSITION_TARGET_LOCAL_NED and ATTITUDE, unsigned and signed, beside two baselines measured in the same
// run on the same frame bytes: a memcpy of the frame, and the X.25 CRC alone.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "vdt/mavlink/mavlink.hpp"

namespace {

using namespace vdt::mavlink;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kFrames = 20000;
constexpr int kRepeats = 7;

// Best of kRepeats: ns per frame. `setup` runs untimed before each repeat; the body's result goes to `guard`
// so the work cannot be optimised away.
template <class Setup, class Body>
double measure(std::uint64_t& guard, Setup&& setup, Body&& body) {
  double best = 1e30;
  for (int r = 0; r < kRepeats; ++r) {
    setup();
    const auto t0 = Clock::now();
    const std::uint64_t result = body();
    const auto t1 = Clock::now();
    guard += result;
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / kFrames);
  }
  return best;
}

template <Message M>
std::vector<M> messages(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-100.0F, 100.0F);
  std::vector<M> out(64);
  for (auto& m : out) {
    if constexpr (std::is_same_v<M, SetPositionTargetLocalNed>) {
      m.time_boot_ms = static_cast<std::uint32_t>(rng());
      m.target_system = 1;
      m.target_component = 1;
      m.type_mask = typemask::velocity_yaw;
      m.vx = u(rng);
      m.vy = u(rng);
      m.vz = u(rng);
      m.yaw = u(rng);
    } else {
      m.time_boot_ms = static_cast<std::uint32_t>(rng());
      m.roll = u(rng);
      m.pitch = u(rng);
      m.yaw = u(rng);
      m.rollspeed = u(rng);
      m.pitchspeed = u(rng);
      m.yawspeed = u(rng);
    }
  }
  return out;
}

struct Row {
  std::string name;
  double ns;
  std::size_t bytes;
};

template <Message M>
void run_message(std::vector<Row>& rows, const char* label, std::uint64_t& guard) {
  const auto msgs = messages<M>(7);
  const SigningKey key = SigningKey::from_passphrase("bench");
  for (const bool sign : {false, true}) {
    // A fixed clock: the signer then counts last + 1, the verifier's 60 s window stays put.
    const UnixClock clock = [] { return kSigningEpochUnixUs + 300'000'000'000ULL; };
    const std::string suffix = std::string(label) + (sign ? " signed" : " unsigned");

    // Frames for the decode side and the baselines: each with its own timestamp, so none is a replay.
    std::vector<Frame> frames(kFrames);
    {
      Sender s(1, 1, sign ? std::optional<Signer>(Signer(key, 0, clock)) : std::nullopt);
      for (std::size_t i = 0; i < kFrames; ++i) {
        s.encode(msgs[i % msgs.size()], frames[i]);
      }
    }
    const std::size_t frame_bytes = frames[0].size;

    std::array<std::uint8_t, kMaxFrameLen> copy_to{};
    const double memcpy_ns = measure(
        guard, [] {},
        [&] {
          std::uint64_t acc = 0;
          for (const Frame& f : frames) {
            std::memcpy(copy_to.data(), f.raw.data(), f.size);
            acc += copy_to[f.size - 1];
          }
          return acc;
        });
    const double crc_ns = measure(
        guard, [] {},
        [&] {
          std::uint64_t acc = 0;
          for (const Frame& f : frames) {
            acc += crc_x25(
                std::span<const std::uint8_t>(f.raw.data() + 1, kHeaderLenV2 - 1 + f.payload_length()));
          }
          return acc;
        });

    std::optional<Sender> sender;
    Frame out;
    const double encode_ns = measure(
        guard,
        [&] { sender.emplace(1, 1, sign ? std::optional<Signer>(Signer(key, 0, clock)) : std::nullopt); },
        [&] {
          std::uint64_t acc = 0;
          for (std::size_t i = 0; i < kFrames; ++i) {
            sender->encode(msgs[i % msgs.size()], out);
            acc += out.raw[out.size - 1];
          }
          return acc;
        });

    std::optional<StreamParser> parser;
    const double decode_ns = measure(
        guard,
        [&] {
          std::optional<SignatureVerifier> v;
          if (sign) {
            v.emplace(key, SigningPolicy{}, clock);
          }
          parser.emplace(ParserConfig{}, std::move(v));
        },
        [&] {
          std::uint64_t acc = 0;
          for (const Frame& f : frames) {  // one frame per datagram, as UDP delivers setpoints
            parser->feed_datagram(f.bytes(), [&acc](const Frame& got) {
              if (const auto m = decode<M>(got)) {
                acc += m->time_boot_ms;
              }
            });
          }
          if (parser->stats().frames != kFrames) {
            std::fprintf(stderr, "decode lost frames: %s\n", to_string(parser->stats()).c_str());
            std::exit(1);
          }
          return acc;
        });

    rows.push_back({"baseline memcpy  " + suffix, memcpy_ns, frame_bytes});
    rows.push_back({"baseline crc     " + suffix, crc_ns, frame_bytes});
    rows.push_back({"encode           " + suffix, encode_ns, frame_bytes});
    rows.push_back({"parse+decode     " + suffix, decode_ns, frame_bytes});
  }
}

}  // namespace

int main() {
  std::vector<Row> rows;
  std::uint64_t guard = 0;
  run_message<SetPositionTargetLocalNed>(rows, "SET_POSITION_TARGET_LOCAL_NED", guard);
  run_message<Attitude>(rows, "ATTITUDE", guard);
  std::printf("%-52s %6s %10s %14s %10s %10s\n", "case", "bytes", "ns/frame", "frames/s", "x memcpy",
              "x crc");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const std::size_t group = i / 4 * 4;  // baselines of the same message and signing mode
    std::printf("%-52s %6zu %10.1f %14.0f %10.2f %10.2f\n", r.name.c_str(), r.bytes, r.ns, 1e9 / r.ns,
                r.ns / rows[group].ns, r.ns / rows[group + 1].ns);
  }
  std::printf("(ratios: time per frame relative to the baseline on the same bytes; guard %llu)\n",
              static_cast<unsigned long long>(guard % 10));
  return 0;
}
