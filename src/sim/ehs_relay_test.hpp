#pragma once
// Ziegler–Nichols design of the EHS PID (paper B §4.1: "experimentally tuned by the
// Ziegler–Nichols method") from a relay experiment on the simulated rig (Åström &
// Hägglund, Automatica 20 (1984)): the valve command switches between ±d with the sign
// of the force error F_set − (p1 − p2)·A, the loop settles into a limit cycle of period
// T_u and force amplitude a, and the describing function of the relay gives the
// ultimate gain K_u = 4·d/(π·a). The classic rule (control/pid.hpp, ziegler_nichols)
// then gives kp = 0.6·K_u, ki = 2·kp/T_u, kd = kp·T_u/8. Only the rig's pressure
// sensors are used; the design never sees a paper figure or an uncompensated run.
#include <vector>

#include "ehctl/control/pid.hpp"
#include "sim/ehs_scenario.hpp"

namespace ehctl::sim {

struct RelayTestResult {
  double relay_amplitude = 0;  ///< d [-] of the valve command
  double amplitude_n = 0;      ///< a [N]: mean half peak-to-peak of the force per cycle
  double ultimate_period_s = 0;
  double ultimate_gain = 0;    ///< K_u = 4d/(πa) [1/N]
  int cycles = 0;              ///< full cycles averaged
};

/// Period and amplitude of a recorded relay oscillation `e(t)` (its mean removed):
/// the period is the mean interval between upward zero crossings, the amplitude the
/// mean of (max − min)/2 over those cycles. `cycles` 0 if fewer than two crossings.
RelayTestResult analyse_relay_oscillation(const std::vector<double>& t,
                                          const std::vector<double>& e, double relay_amplitude);

/// The relay experiment on the plant of `options` (spring attached, held at
/// `setpoint_n`): `duration_s` of relay control, the first `settle_s` discarded.
RelayTestResult ehs_relay_test(const EhsScenarioOptions& options, double setpoint_n = 1650.0,
                               double relay_amplitude = 0.02, double duration_s = 2.0,
                               double settle_s = 0.5);

/// Ziegler–Nichols PID gains from a relay result, on top of `base` (limits,
/// anti-windup, derivative filter stay).
control::Pid<double>::Params ziegler_nichols_from_relay(const RelayTestResult& relay,
                                                        control::Pid<double>::Params base);

}  // namespace ehctl::sim
