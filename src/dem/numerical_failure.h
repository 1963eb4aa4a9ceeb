#pragma once
// A simulation that went numerically wrong: not a programming error and not bad input, but a
// state the run must not continue from. It names the step, the ball, the quantity and the likely
// cause, so that an unattended study can journal it and go on.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace millopt::dem {

struct FailureReport {
  long step = 0;
  double time = 0.0;            // [s]
  std::uint32_t ball = 0;       // caller's id of the ball
  std::string quantity;         // e.g. "position", "velocity", "overlap"
  std::string cause;            // likely cause
  std::string suggestion;       // what to change
};

class NumericalFailure : public std::runtime_error {
 public:
  explicit NumericalFailure(FailureReport r)
      : std::runtime_error("numerical failure at step " + std::to_string(r.step) + " (t = " + std::to_string(r.time) +
                           " s), ball " + std::to_string(r.ball) + ": " + r.quantity + ": " + r.cause +
                           (r.suggestion.empty() ? "" : "; " + r.suggestion)),
        report_(std::move(r)) {}
  const FailureReport& report() const { return report_; }

 private:
  FailureReport report_;
};

}  // namespace millopt::dem
