#pragma once
// Fixed-step RK4 for the tests: the models are smooth enough between rate-limit kinks that a
// small step reproduces their analytic responses to far below the test tolerances.

#include <array>
#include <cstddef>

namespace vdt::propulsion::test {

// f(const std::array<double, N>& x, std::array<double, N>& xdot)
template <std::size_t N, class F>
void rk4Step(std::array<double, N>& x, double dt, F&& f) {
  std::array<double, N> k1{}, k2{}, k3{}, k4{}, tmp{};
  f(x, k1);
  for (std::size_t i = 0; i < N; ++i) tmp[i] = x[i] + 0.5 * dt * k1[i];
  f(tmp, k2);
  for (std::size_t i = 0; i < N; ++i) tmp[i] = x[i] + 0.5 * dt * k2[i];
  f(tmp, k3);
  for (std::size_t i = 0; i < N; ++i) tmp[i] = x[i] + dt * k3[i];
  f(tmp, k4);
  for (std::size_t i = 0; i < N; ++i) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

}  // namespace vdt::propulsion::test
