#pragma once
/// @file
/// What a plant node shares when its actuator takes one number held over the tick and
/// its fail-safe is that number at 0 (the EHS valve at centre, the DC motor's 0 V): the
/// scenario's run length and its repetition, the plant with its state, sensors and
/// scoring, the command slot the watchdog clears. A plant adds its constructor (the
/// command subscription), the sample it publishes and its status.
///
/// `Node` (CRTP) provides, as static functions of its scenario options `o`:
/// `scenario_ticks(o)`, `make_plant(o)` (throws cli::InputError), `initial_state(plant,
/// o)` and `check(o)` (the sensors and controller parameters, throws cli::InputError).
#include <cmath>
#include <cstdint>

#include "plant_loop.hpp"

namespace ehctl::bridge {

/// A plant node's options: the loop's and its scenario's.
template <typename Scenario>
struct ScenarioPlantNodeOptions : PlantLoopOptions {
  Scenario scenario{};
};

/// Samples in a run: the scenario samples t = 0..duration inclusive (n + 1 samples, as
/// `ehctl sim`); a longer `duration_s` runs to its end the same way.
inline std::int64_t plant_run_ticks(double duration_s, std::int64_t scenario_ticks) {
  if (!(duration_s > 0)) return scenario_ticks + 1;
  return static_cast<std::int64_t>(std::llround(duration_s / kPlantTick)) + 1;
}

template <typename Node, typename Scenario, typename Plant, typename Sensors, typename Scoring,
          typename StatusMessage>
class HeldCommandPlantNode : public PlantLoop {
 public:
  using Options = ScenarioPlantNodeOptions<Scenario>;

  bool fail_safe() const { return watchdog_.tripped(); }
  /// The scenario's metrics (its first pass) so far.
  auto metrics() const { return scoring_.metrics(); }

 protected:
  HeldCommandPlantNode(LcmInterface& lcm, const Options& options)
      : PlantLoop(lcm, options, plant_run_ticks(options.duration_s, Node::scenario_ticks(options.scenario))),
        options_(options),
        plant_(Node::make_plant(options.scenario)),
        state_(Node::initial_state(plant_, options.scenario)),
        sensors_(checked(options.scenario).sensors, options.scenario.seed),
        scoring_(options.scenario),
        scenario_ticks_(Node::scenario_ticks(options.scenario)) {}

  /// The scenario's time of tick k [s]; runs longer than the scenario repeat it.
  double scenario_time(std::int64_t k) const {
    const std::int64_t k_ref = k <= scenario_ticks_ || scenario_ticks_ == 0 ? k : k % scenario_ticks_;
    return double(k_ref) * kPlantTick;
  }
  /// Tick k lies in the scenario's first pass (the one the metrics score).
  bool scored(std::int64_t k) const { return k <= scenario_ticks_; }

  Options options_;
  Plant plant_;
  typename Plant::State state_;
  Sensors sensors_;
  Scoring scoring_;
  StatusMessage status_{};
  double command_ = 0;  ///< the newest valid command
  double applied_ = 0;  ///< what the plant got over the last tick

 private:
  static const Scenario& checked(const Scenario& o) {
    Node::check(o);
    return o;
  }
  void watchdog_changed(bool tripped) override {
    if (tripped) command_ = 0;
  }
  void apply_tick(std::int64_t, bool) override {
    applied_ = watchdog_.tripped() ? 0.0 : command_;
    plant_.step(state_, applied_, kPlantTick);
  }
  const char* mode_name() const override { return fail_safe() ? "fail-safe" : "active"; }

  std::int64_t scenario_ticks_;
};

}  // namespace ehctl::bridge
