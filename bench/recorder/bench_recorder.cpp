// bench_recorder [samples] [dir]: the recorder's path without DDS — CDR serialisation of VehicleState-sized
// samples on a producer thread, the bounded queue, the writer thread and MCAP zstd-1 chunks — beside a
// baseline in the same run: a plain sequential fwrite() of the same CDR bytes (1 MiB stdio buffer).
//  1. saturated: the producer waits for room when the queue is full (nothing lost): the sustained maximum;
//  2. paced at 200 000 samples/s with a producer that never waits (as a DDS callback): overflow must be 0.
// Every run is read back and counted. Median of 3 alternating runs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "vdt/mcap/reader.hpp"
#include "vdt/recorder/catalog.hpp"
#include "vdt/recorder/cdr.hpp"
#include "vdt/recorder/recording.hpp"

namespace rec = vdt::recorder;
namespace msg = vdt::msg;
namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

namespace {

// 16 vehicles of smoothly varying state: compresses about as poorly as real telemetry.
msg::VehicleState make_state(uint32_t i) {
  msg::VehicleState s;
  const double t = i * 0.01;
  s.vehicle_id("kp2-" + std::to_string(i % 16));
  s.sequence_number(i);
  s.stamp_ns(1'800'000'000'000'000'000 + static_cast<int64_t>(i) * 10'000'000);
  s.sim_time_s(t);
  s.position_ned_m().x(100 * std::sin(t * 0.1 + i % 16));
  s.position_ned_m().y(100 * std::cos(t * 0.1));
  s.position_ned_m().z(-50 - std::sin(t));
  s.velocity_ned_mps().x(10 * std::cos(t * 0.1));
  s.velocity_ned_mps().y(-10 * std::sin(t * 0.1));
  s.velocity_ned_mps().z(std::cos(t) * 0.3);
  s.attitude().w(std::cos(t * 0.05));
  s.attitude().z(std::sin(t * 0.05));
  s.body_rates_radps().z(0.05 * std::cos(t * 0.05));
  s.airspeed_mps(25 + std::sin(t));
  s.alpha_rad(0.05 + 0.01 * std::sin(t * 3));
  for (int k = 0; k < 4; ++k) s.actuators().rotor_throttle()[k] = 0.5 + 0.1 * std::sin(t + k);
  s.force_body_n().z(-9.81 * 1500 + std::sin(t * 7));
  s.battery().voltage_v(48 - t * 1e-4);
  s.battery().state_of_charge(1 - t * 1e-5);
  s.aerodb_version("kp2@1.0");
  return s;
}

struct Result {
  double seconds = 0;
  uint64_t overflow = 0;
};

// pace_hz 0: saturate with backpressure; else offer at that rate and never wait.
Result run_recorder(const std::vector<msg::VehicleState>& samples, const fs::path& dir, double pace_hz) {
  fs::remove_all(dir);
  rec::RecordingOptions o;
  o.directory = dir;
  o.base_name = "bench";
  o.queue_capacity = 65536;
  rec::Recording r(o);
  std::vector<uint16_t> channels{r.add_channel(rec::channel_spec(vdt::bus::topics::twin_state)),
                                 r.add_channel(rec::channel_spec(vdt::bus::topics::physical_state))};
  r.start();
  const auto t0 = clock_type::now();
  for (size_t i = 0; i < samples.size(); ++i) {
    if (pace_hz > 0) {
      const auto due =
          t0 + std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(i) * 1e9 / pace_hz));
      while (clock_type::now() < due) {
      }
    }
    const uint64_t now = static_cast<uint64_t>(samples[i].stamp_ns());
    rec::QueuedSample q{channels[i % 2], now, now - 1000, rec::serialize_cdr(samples[i])};
    if (pace_hz > 0) {
      r.offer(std::move(q));
    } else {
      // A refused sample is left untouched by offer(), so it can be offered again.
      while (!r.offer(std::move(q))) std::this_thread::yield();
    }
  }
  r.close();
  Result res;
  res.seconds = std::chrono::duration<double>(clock_type::now() - t0).count();
  res.overflow = r.total_overflow();
  vdt::mcap::Reader check((dir / "bench.mcap").string());
  const uint64_t n = check.statistics().message_count;
  const uint64_t want = samples.size() - (pace_hz > 0 ? res.overflow : 0);
  if (n != want) {
    std::fprintf(stderr, "bench_recorder: read back %llu messages, expected %llu\n",
                 static_cast<unsigned long long>(n), static_cast<unsigned long long>(want));
    std::exit(1);
  }
  return res;
}

double run_baseline(const std::vector<std::vector<uint8_t>>& bytes, const fs::path& file) {
  const auto t0 = clock_type::now();
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) {
    std::perror(file.c_str());
    std::exit(1);
  }
  std::vector<char> buffer(1 << 20);
  std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
  for (const auto& b : bytes) std::fwrite(b.data(), 1, b.size(), f);
  std::fclose(f);
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const size_t n = argc > 1 ? std::stoul(argv[1]) : 400000;
  const fs::path dir = argc > 2 ? fs::path(argv[2]) : fs::temp_directory_path() / "vdt_bench_recorder";
  fs::create_directories(dir);
  std::vector<msg::VehicleState> samples;
  std::vector<std::vector<uint8_t>> bytes;
  samples.reserve(n);
  uint64_t payload = 0;
  for (size_t i = 0; i < n; ++i) {
    samples.push_back(make_state(static_cast<uint32_t>(i)));
    bytes.push_back(rec::serialize_cdr(samples.back()));
    payload += bytes.back().size();
  }
  const double mb = static_cast<double>(payload) / 1e6;
  std::printf("%zu VehicleState samples, %.0f bytes of CDR each, %.1f MB\n", n,
              static_cast<double>(payload) / n, mb);

  std::vector<double> rec_s, base_s;
  for (int k = 0; k < 3; ++k) {
    base_s.push_back(run_baseline(bytes, dir / "baseline.bin"));
    rec_s.push_back(run_recorder(samples, dir / "saturated", 0).seconds);
  }
  const double r = median(rec_s), b = median(base_s);
  std::printf("recorder path (serialize + queue + MCAP zstd-1), saturated: %9.0f samples/s %7.1f MB/s\n",
              n / r, mb / r);
  std::printf("baseline fwrite of the same bytes:                          %9.0f samples/s %7.1f MB/s\n",
              n / b, mb / b);
  std::printf("ratio recorder / fwrite: %.3f\n", b / r);

  const double pace = 200000;
  const auto paced = run_recorder(samples, dir / "paced", pace);
  std::printf("paced at %.0f samples/s, producer never waits: achieved %.0f samples/s, overflow %llu (%s)\n",
              pace, n / paced.seconds, static_cast<unsigned long long>(paced.overflow),
              paced.overflow == 0 ? "nothing lost" : "LOST SAMPLES");
  std::printf("target >= 200000 samples/s with nothing lost: %s\n",
              n / r >= 200000 && paced.overflow == 0 ? "met" : "NOT met");
  fs::remove_all(dir);
  return 0;
}
