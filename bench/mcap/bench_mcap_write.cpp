// Sustained MCAP recording throughput: VehicleState-sized (~400 B) CDR messages on 16 vehicle topics into
// zstd chunks, read back to prove nothing was lost, beside a plain fwrite() of the very same bytes in the
// same run. Usage: bench_mcap_write [messages=500000] [directory=<build>/bench/mcap_tmp] [--fdatasync]

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "vdt/mcap/reader.hpp"
#include "vdt/mcap/writer.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using vdt::mcap::Bytes;

constexpr int kVehicles = 16;
constexpr std::size_t kDistinct = 32768;  // payloads cycled; 13 MB, far beyond any zstd window used here

// A CDR-like VehicleState: encapsulation header, id string, time, then 48 doubles of smooth state
// (position, velocity, attitude, rates, rotor states...). Smoothly varying doubles compress about as
// badly as real telemetry does.
Bytes vehicle_state(std::size_t i) {
  Bytes b = {0x00, 0x01, 0x00, 0x00};
  const std::string id = "KP2-" + std::to_string(i % kVehicles);
  const std::uint32_t n = static_cast<std::uint32_t>(id.size() + 1);
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<std::uint8_t>(n >> (8 * k)));
  b.insert(b.end(), id.begin(), id.end());
  b.push_back(0);
  while ((b.size() - 4) % 8 != 0) b.push_back(0);
  const double t = static_cast<double>(i) * 0.01;
  for (int k = 0; k < 48; ++k) {
    const double v = std::sin(t * (1.0 + 0.1 * k) + k) * (10.0 + k) + 1e-3 * static_cast<double>(i % 97);
    std::uint8_t raw[8];
    std::memcpy(raw, &v, 8);
    b.insert(b.end(), raw, raw + 8);
  }
  return b;
}

struct Run {
  double seconds = 0;
  std::uint64_t file_bytes = 0;
};

Run run_mcap(const std::string& path, const std::vector<Bytes>& payloads, std::size_t n,
             vdt::mcap::Compression compression, vdt::mcap::SyncPolicy sync) {
  vdt::mcap::WriterOptions o;
  o.compression = compression;
  o.compression_level = 1;
  o.chunk_size = 1024 * 1024;
  o.sync = sync;
  const auto start = Clock::now();
  vdt::mcap::Writer w(path, o);
  const auto schema = w.add_schema(
      "vdt::msg::VehicleState", "omgidl",
      "module vdt { module msg { struct VehicleState { string id; double t; double s[48]; }; }; };");
  std::vector<std::uint16_t> channels;
  for (int v = 0; v < kVehicles; ++v)
    channels.push_back(w.add_channel(schema, "vdt/vehicle/" + std::to_string(v) + "/state", "cdr"));
  std::uint64_t t = 1'700'000'000'000'000'000ull;
  for (std::size_t i = 0; i < n; ++i) {
    t += 5'000;  // 200 kHz of log time
    w.write(channels[i % kVehicles], t, t, payloads[i % kDistinct]);
  }
  w.close();
  Run r;
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  r.file_bytes = std::filesystem::file_size(path);
  return r;
}

Run run_fwrite(const std::string& path, const std::vector<Bytes>& payloads, std::size_t n, bool sync) {
  const auto start = Clock::now();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::perror(path.c_str());
    std::exit(1);
  }
  std::vector<char> buffer(1024 * 1024);
  std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
  std::size_t since_sync = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Bytes& p = payloads[i % kDistinct];
    std::fwrite(p.data(), 1, p.size(), f);
    since_sync += p.size();
    if (sync && since_sync >= buffer.size()) {  // the same durability as the writer's per-chunk fdatasync
      std::fflush(f);
      ::fdatasync(::fileno(f));
      since_sync = 0;
    }
  }
  std::fflush(f);
  if (sync) ::fdatasync(::fileno(f));
  std::fclose(f);
  Run r;
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  r.file_bytes = std::filesystem::file_size(path);
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Reads the file back: every message must be there, per channel, in log-time order.
bool verify(const std::string& path, std::size_t n) {
  vdt::mcap::Reader r(path);
  std::size_t count = 0;
  std::uint64_t last = 0;
  bool ordered = true;
  r.for_each_message({}, [&](const vdt::mcap::MessageView& m) {
    ordered = ordered && m.log_time >= last;
    last = m.log_time;
    ++count;
  });
  std::uint64_t per_channel = 0;
  for (const auto& [id, c] : r.statistics().channel_message_counts) per_channel += c;
  return count == n && per_channel == n && ordered;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 500'000;
  std::filesystem::path dir = std::filesystem::path(VDT_BINARY_DIR) / "bench" / "mcap_tmp";
  bool fdatasync = false;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--fdatasync") {
      fdatasync = true;
    } else if (positional++ == 0) {
      n = std::stoul(a);
    } else {
      dir = a;
    }
  }
  std::filesystem::create_directories(dir);
  std::vector<Bytes> payloads;
  payloads.reserve(kDistinct);
  std::uint64_t cycle_bytes = 0;
  for (std::size_t i = 0; i < kDistinct; ++i) {
    payloads.push_back(vehicle_state(i));
    cycle_bytes += payloads.back().size();
  }
  std::uint64_t payload_bytes = 0;
  for (std::size_t i = 0; i < n; ++i) payload_bytes += payloads[i % kDistinct].size();
  std::printf("messages: %zu x %.0f B (VehicleState-sized CDR), %d topics, %.1f MB of payload, dir %s%s\n", n,
              static_cast<double>(cycle_bytes) / kDistinct, kVehicles, payload_bytes / 1e6, dir.c_str(),
              fdatasync ? ", fdatasync per chunk" : "");

  const auto sync = fdatasync ? vdt::mcap::SyncPolicy::kFdatasync : vdt::mcap::SyncPolicy::kNone;
  const std::string mcap_path = (dir / "bench.mcap").string();
  const std::string raw_path = (dir / "bench.raw").string();
  constexpr int kReps = 3;
  std::vector<double> mcap_s;
  std::vector<double> raw_s;
  std::uint64_t mcap_bytes = 0;
  bool complete = true;
  for (int rep = 0; rep < kReps; ++rep) {
    // Alternate so both see the same page-cache and disk conditions.
    const Run m = run_mcap(mcap_path, payloads, n, vdt::mcap::Compression::kZstd, sync);
    complete = complete && verify(mcap_path, n);
    const Run raw = run_fwrite(raw_path, payloads, n, fdatasync);
    mcap_s.push_back(m.seconds);
    raw_s.push_back(raw.seconds);
    mcap_bytes = m.file_bytes;
  }
  const double ms = median(mcap_s);
  const double rs = median(raw_s);
  std::printf(
      "mcap zstd-1, 1 MiB chunks : %10.0f msg/s  %7.1f MB/s payload  %7.1f MB/s to disk  (file %.1f MB, "
      "ratio %.2f)\n",
      n / ms, payload_bytes / ms / 1e6, mcap_bytes / ms / 1e6, mcap_bytes / 1e6,
      static_cast<double>(payload_bytes) / static_cast<double>(mcap_bytes));
  std::printf("baseline fwrite same bytes: %10.0f msg/s  %7.1f MB/s payload\n", n / rs,
              payload_bytes / rs / 1e6);
  std::printf("mcap / fwrite throughput ratio: %.3f   (median of %d runs)\n", rs / ms, kReps);
  std::printf("read back: %s\n", complete ? "all messages present, in log-time order" : "MESSAGES MISSING");

  for (const auto c : {vdt::mcap::Compression::kLz4, vdt::mcap::Compression::kNone}) {
    const Run m = run_mcap(mcap_path, payloads, n, c, sync);
    const bool ok = verify(mcap_path, n);
    const auto name = vdt::mcap::compression_name(c);
    std::printf("mcap %-5s (1 run)        : %10.0f msg/s  %7.1f MB/s payload  (file %.1f MB)%s\n",
                name.empty() ? "none" : std::string(name).c_str(), n / m.seconds,
                payload_bytes / m.seconds / 1e6, m.file_bytes / 1e6, ok ? "" : "  MESSAGES MISSING");
    complete = complete && ok;
  }
  std::filesystem::remove(mcap_path);
  std::filesystem::remove(raw_path);
  const bool target = n / ms >= 200'000.0;
  std::printf("target >= 200000 msg/s with zstd: %s\n", target ? "met" : "NOT met");
  return complete ? 0 : 1;
}
