// Times a full coefficient-set lookup (24 tables of the KP-2 AeroDB: 6 base, 9 damping, 9 control) against a
// baseline measured in the same run: one 1-D linear interpolation (locate + lerp) on the same alpha
// breakpoints.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <random>
#include <vector>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero/gen/kp2_model.hpp"
#include "vdt/aero/gen/kp2_tables.hpp"

namespace {

// Thread CPU time: on a shared machine, time spent preempted by other processes is not the lookup's.
double cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}
constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<vdt::aero::AeroQuery> make_queries(std::size_t n) {
  std::mt19937 rng(42);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<vdt::aero::AeroQuery> out(n);
  for (auto& q : out) {
    // Mostly the flight envelope, with a share of hover/transition angles.
    const bool large = u(0.0, 1.0) < 0.2;
    q.alpha = large ? u(-180.0, 180.0) * kDeg : u(-10.0, 15.0) * kDeg;
    q.beta = large ? u(-90.0, 90.0) * kDeg : u(-10.0, 10.0) * kDeg;
    q.mach = u(0.0, 0.12);
    q.p_hat = u(-0.1, 0.1);
    q.q_hat = u(-0.05, 0.05);
    q.r_hat = u(-0.1, 0.1);
    q.delta_e = u(-20.0, 20.0) * kDeg;
    q.delta_a = u(-20.0, 20.0) * kDeg;
    q.delta_r = u(-20.0, 20.0) * kDeg;
  }
  return out;
}

// A simulated flight: the state drifts slowly, so consecutive lookups touch neighbouring cells, as they do
// when flight dynamics calls the database at every integrator step.
std::vector<vdt::aero::AeroQuery> make_trajectory(std::size_t n) {
  std::vector<vdt::aero::AeroQuery> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.001 * static_cast<double>(i);  // 1 kHz
    auto& q = out[i];
    q.alpha = (3.0 + 6.0 * std::sin(0.7 * t)) * kDeg;
    q.beta = 4.0 * std::sin(0.45 * t) * kDeg;
    q.mach = 0.07 + 0.01 * std::sin(0.1 * t);
    q.p_hat = 0.02 * std::sin(1.3 * t);
    q.q_hat = 0.01 * std::sin(0.9 * t);
    q.r_hat = 0.01 * std::sin(0.5 * t);
    q.delta_e = -3.0 * kDeg + 5.0 * kDeg * std::sin(0.8 * t);
    q.delta_a = 8.0 * kDeg * std::sin(1.1 * t);
    q.delta_r = 5.0 * kDeg * std::sin(0.6 * t);
  }
  return out;
}

template <class F>
double ns_per_call(std::size_t calls, F&& f) {
  // Best of five runs: the machine is shared, the minimum is the least disturbed figure.
  double best = 1e300;
  for (int run = 0; run < 5; ++run) {
    const double start = cpu_ns();
    f(calls);
    const double ns = cpu_ns() - start;
    best = std::min(best, ns / static_cast<double>(calls));
  }
  return best;
}

}  // namespace

int main() {
  const vdt::aero::AeroDb linear = vdt::aero::read_aerodb(VDT_KP2_AERODB);
  const vdt::aero::gen::Kp2Model model;
  const vdt::aero::AeroDb pchip = vdt::aero::gen::build_kp2_aerodb(model, vdt::aero::gen::default_kp2_grid(),
                                                                   vdt::aero::Interpolation::kPchip, "bench");
  const auto random = make_queries(4096);
  const auto trajectory = make_trajectory(1 << 16);
  const auto& alpha_bp = linear.tables()[0].axis(0).breakpoints;
  const std::vector<double> cl_alpha(alpha_bp.size(), 0.1);
  const std::size_t calls = 2'000'000;

  volatile double sink = 0.0;
  auto one_d = [&](const std::vector<vdt::aero::AeroQuery>& queries) {
    return [&](std::size_t n) {
      const std::size_t mask = queries.size() - 1;
      double acc = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const auto loc = vdt::aero::locate(alpha_bp, queries[i & mask].alpha);
        acc += cl_alpha[loc.index] + loc.t * (cl_alpha[loc.index + 1] - cl_alpha[loc.index]);
      }
      sink = sink + acc;
    };
  };
  auto full = [&](const vdt::aero::AeroDb& db, const std::vector<vdt::aero::AeroQuery>& queries) {
    return [&](std::size_t n) {
      const std::size_t mask = queries.size() - 1;
      double acc = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const auto c = db.evaluate(queries[i & mask]);
        acc += c.CL + c.CD + c.Cm + c.CY + c.Cl + c.Cn;
      }
      sink = sink + acc;
    };
  };

  std::printf("AeroDB %s v%s: %zu tables\n", linear.info().id.c_str(), linear.info().version.c_str(),
              linear.tables().size());
  const std::pair<const char*, const std::vector<vdt::aero::AeroQuery>*> sets[] = {
      {"trajectory (1 kHz flight, cache-warm)", &trajectory},
      {"random over the envelope (cache-cold)", &random}};
  for (const auto& [label, queries] : sets) {
    const double baseline = ns_per_call(calls, one_d(*queries));
    const double full_linear = ns_per_call(calls, full(linear, *queries));
    const double full_pchip = ns_per_call(calls / 8, full(pchip, *queries));
    std::printf("queries: %s\n", label);
    std::printf("  baseline  1-D linear interpolation        %8.1f ns/lookup\n", baseline);
    std::printf("  full set  linear tables (6 coefficients)  %8.1f ns/lookup  = %6.1f x baseline\n",
                full_linear, full_linear / baseline);
    std::printf("  full set  pchip tables  (6 coefficients)  %8.1f ns/lookup  = %6.1f x baseline\n",
                full_pchip, full_pchip / baseline);
  }
  return 0;
}
