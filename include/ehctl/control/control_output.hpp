#pragma once
/// @file
/// What every controller's `step(State&, const Input&) const` returns.
///
/// One meaning of "fault", per call: `fault == true` says this output is the safe one
/// — the controller did not compute a new command, because its parameters are invalid
/// (checked once at construction; `command` is then 0) or this call's input was not
/// usable (non-finite, dt <= 0; `command` is then the last valid one). The next good
/// call clears it. `State::fault_count` counts the faulted calls since the state was
/// made: the latched view, for a status report.

namespace ehctl::control {

template <typename T>
struct ControlOutput {
  T command = T(0);    ///< actuator command [the controller's unit]
  T reference = T(0);  ///< what the loop tracked this call (setpoint, p_des, F_cmd + F̂)
  T estimate = T(0);   ///< the friction estimate fed forward this call (0 if none)
  bool fault = false;  ///< this output is the safe one (see the file comment)
};

/// `out` marked as the safe output of a faulted call, counted in `state.fault_count`.
template <class Output, class State>
Output faulted(Output out, State& state) {
  ++state.fault_count;
  out.fault = true;
  return out;
}

}  // namespace ehctl::control
