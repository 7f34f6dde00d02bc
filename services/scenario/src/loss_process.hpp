// Which datagrams a poor radio loses. Radio links lose in bursts (a fade, a burst of interference), and a
// burst is what empties PX4's COM_OF_LOSS_T window, so independent losses alone would make a link look safer
// than it is. The model is Gilbert's two-state chain: whether the next datagram is lost depends on whether
// the last one was. Its two numbers are what a link test reports: the mean share lost (loss_ratio) and the
// mean length of a run of consecutive losses (burst_length, in datagrams). With burst_length =
// 1 / (1 - loss_ratio) the chain forgets its state and every datagram is lost independently (Bernoulli);
// that is the default.
#pragma once

#include <algorithm>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "text.hpp"

namespace vdt::scenario {

class LossProcess {
 public:
  LossProcess() = default;  // loses nothing

  // loss_ratio in [0, 1); burst_length at least independent_burst_length(loss_ratio). Throws
  // std::invalid_argument naming the parameter otherwise.
  LossProcess(double loss_ratio, std::optional<double> burst_length) {
    if (!(loss_ratio >= 0.0 && loss_ratio < 1.0))
      throw std::invalid_argument("loss_ratio " + number(loss_ratio) + " is not in [0, 1)");
    if (loss_ratio == 0.0) return;
    const double independent = independent_burst_length(loss_ratio);
    const double length = burst_length.value_or(independent);
    // A little slack so that the independent length written out in decimals is accepted.
    if (!(length >= independent * (1.0 - 1e-9)))
      throw std::invalid_argument("burst_length " + number(length) + " is shorter than the " +
                                  number(independent) + " datagrams that independent losses of " +
                                  number(loss_ratio) + " already give");
    // Stationary share lost = after_kept / (after_kept + 1 / length) = loss_ratio.
    after_lost_ = 1.0 - 1.0 / length;
    after_kept_ = std::min(1.0, loss_ratio / (length * (1.0 - loss_ratio)));
  }

  // The mean run of losses when each datagram is lost on its own with probability loss_ratio.
  static double independent_burst_length(double loss_ratio) { return 1.0 / (1.0 - loss_ratio); }

  bool lose(std::mt19937& random) {
    if (after_kept_ == 0.0) return false;
    last_lost_ = std::bernoulli_distribution(last_lost_ ? after_lost_ : after_kept_)(random);
    return last_lost_;
  }

 private:
  double after_kept_ = 0.0, after_lost_ = 0.0;  // P(lost | the last one was kept / lost)
  bool last_lost_ = false;
};

}  // namespace vdt::scenario
