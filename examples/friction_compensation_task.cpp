// An ECU-style 1 kHz task using LuGre friction on float as a compensator.
//
// The ECU calls `FrictionCompensator::tick()` once per millisecond with the measured
// piston velocity and the force the outer loop asks for; the task adds the friction
// the actuator will have to overcome (feed-forward compensation) and limits the
// result. Everything the task owns is a fixed-size member: no heap, no exceptions,
// no I/O inside `tick()`. The model is validated once at start-up and the task
// refuses to run (outputs zero, raises a fault flag) if its parameters are bad or an
// input is not finite.
//
// main() stands in for the scheduler: it drives the task for 4 s against a
// velocity profile with reversals and stick phases, and prints a summary afterwards
// (printing happens outside the task, as a host would log over CAN or UART).
#include <cmath>
#include <cstdio>

#include "ehctl/core/math.hpp"
#include "ehctl/friction/lugre.hpp"

namespace {

class FrictionCompensator {
 public:
  using Model = ehctl::friction::Lugref;

  static constexpr float kDt = 1e-3f;           ///< task period [s]
  static constexpr float kForceLimit = 4000.0f;  ///< actuator force limit [N]

  explicit FrictionCompensator(const Model::Params& params = Model::Params{})
      : model_(params), state_(model_.initial_state()), fault_(!model_.status()) {}

  /// One task tick. @param velocity measured piston velocity [m/s]
  /// @param force_request force the outer loop wants delivered [N]
  /// @return actuator force command [N], friction feed-forward included
  float tick(float velocity, float force_request) {
    if (fault_ || !std::isfinite(velocity) || !std::isfinite(force_request)) {
      fault_ = true;  // latched; a supervisor clears it with reset()
      return 0.0f;
    }
    // F(t_k) with z(t_k) and v_k, then advance z over the tick with v_k held.
    friction_ = model_.force(state_, velocity);
    model_.step(state_, velocity, kDt);
    return ehctl::saturate(force_request + friction_, kForceLimit);
  }

  void reset() {
    state_ = model_.initial_state();
    fault_ = !model_.status();
  }

  bool fault() const { return fault_; }
  float last_friction() const { return friction_; }
  const char* status_field() const { return model_.status().field(); }

 private:
  const Model model_;
  Model::State state_;
  bool fault_;
  float friction_ = 0.0f;
};

// Piston velocity the scheduler feeds in: 0.5 Hz sine, 0.04 m/s, with a stick phase
// (velocity exactly zero) around each reversal.
float velocity_at(int tick) {
  const float t = static_cast<float>(tick) * FrictionCompensator::kDt;
  const float v = 0.04f * std::sin(2.0f * 3.14159265f * 0.5f * t);
  return std::fabs(v) < 0.005f ? 0.0f : v;
}

}  // namespace

int main() {
  FrictionCompensator task;  // lives for the whole run, as a static task object would
  if (task.fault()) {
    std::printf("friction parameters invalid: %s\n", task.status_field());
    return 1;
  }

  constexpr int kTicks = 4000;
  float peak_positive = 0.0f;
  float peak_negative = 0.0f;
  float last_command = 0.0f;
  for (int k = 0; k < kTicks; ++k) {
    last_command = task.tick(velocity_at(k), 1000.0f);  // constant 1 kN request
    peak_positive = std::fmax(peak_positive, task.last_friction());
    peak_negative = std::fmin(peak_negative, task.last_friction());
  }

  std::printf("ticks: %d (%.1f s at 1 kHz)\n", kTicks, kTicks * FrictionCompensator::kDt);
  std::printf("peak compensation: %+.1f N / %+.1f N\n", peak_positive, peak_negative);
  std::printf("last command: %.1f N, fault: %s\n", last_command, task.fault() ? "yes" : "no");

  // A non-finite measurement latches the fault and zeroes the command.
  const float command = task.tick(std::nanf(""), 1000.0f);
  std::printf("after NaN input: command %.1f N, fault: %s\n", command,
              task.fault() ? "yes" : "no");
  return task.fault() ? 0 : 1;
}
