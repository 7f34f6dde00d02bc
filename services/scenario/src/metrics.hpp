// What the scenario measures while it runs, from the bus: twin and physical VehicleStates, ControlSetpoints, and
// the engaged windows (a fault ends one, a re-engagement opens the next). Thread-safe: the bus callbacks add,
// the main thread reads the summary.
#pragma once

#include <cmath>
#include <cstdint>
#include <mutex>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace vdt::scenario {

struct StateSample {
  int64_t stamp_ns;
  double p[3];
  double v[3];
};

struct SetpointSample {
  int64_t stamp_ns;
  int64_t twin_stamp_ns;
};

class Metrics {
 public:
  void add_twin(const StateSample& s);
  void add_physical(const StateSample& s);
  void add_setpoint(const SetpointSample& s);
  void add_window(int64_t begin_ns, int64_t end_ns);  // an engaged interval; empty ones are ignored

  // Over the engaged windows: setpoint rate (mean and the lowest/highest whole second), latency percentiles
  // twin stamp -> setpoint, and RMS / maximum |twin - aircraft| of position and velocity with the twin
  // linearly interpolated to each physical stamp; and the aircraft's response lag behind the twin.
  nlohmann::json summary() const;

  // What the bus delivered between two instants (by stamp): the twin's samples and the longest stretch without
  // one (the ends of the interval count), and the setpoints with their largest twin age (setpoint stamp - the
  // twin stamp it was made from). A fault on the bus is judged by these.
  struct Delivered {
    std::size_t twin_samples = 0;
    double longest_twin_gap_s = 0;
    std::size_t setpoints = 0;
    double max_setpoint_age_s = 0;
  };
  Delivered delivered(int64_t begin_ns, int64_t end_ns) const;

 private:
  mutable std::mutex mutex_;
  std::vector<StateSample> twin_, physical_;
  std::vector<SetpointSample> setpoints_;
  std::vector<std::pair<int64_t, int64_t>> windows_;
  bool in_window(int64_t t) const;
  struct SyncError {
    double sum_p2 = 0, sum_v2 = 0, max_p = 0, max_v = 0;
    size_t samples = 0;
    double rms_or_null(double sum) const { return samples ? std::sqrt(sum / static_cast<double>(samples)) : -1.0; }
  };
  SyncError sync_error(const std::vector<StateSample>& twin_by_stamp, int64_t lag_ns) const;
};

double percentile(std::vector<double> values, double q);  // q in [0, 1]; NaN when empty

}  // namespace vdt::scenario
