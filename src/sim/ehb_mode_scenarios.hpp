#pragma once
// The EHB's operating-mode scenarios of `ehctl sim` (paper A §2, the modes of Fig. 1;
// docs/interfaces.md): ehb-boost (booster mode under a pedal-force profile), ehb-regen
// (brake-by-wire blended with regenerative braking on a longitudinal vehicle) and
// ehb-failsafe (the controller dies mid-pedal, the fail-safe supervisor puts the brake
// into backup, the driver brakes on and releases). The HIL plant node runs ehb-failsafe
// with the same pieces.
#include <cstdint>
#include <string>
#include <vector>

#include "ehctl/plant/ehb_failsafe.hpp"
#include "ehctl/plant/ehb_params.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "sim/ehb_mode_params.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::sim {

/// What the mode scenarios add to the trace, one sample per tick.
struct EhbModeTrace {
  std::vector<int> mode;  ///< plant::EhbMode over the tick
  std::vector<double> push_rod_force_n, backup_pressure_pa, speed_m_s, demand_decel_m_s2,
      decel_m_s2, regen_torque_nm;
};

struct EhbModeRunResult {
  EhbRunResult result;
  EhbModeTrace mode;
};

bool is_ehb_mode_scenario(const std::string& scenario);
/// Length [s]: ehb-boost 3.5, ehb-regen 8, ehb-failsafe 2.6.
double ehb_mode_scenario_duration(const std::string& scenario);
/// The plant's mode while the controller is healthy.
plant::EhbMode ehb_working_mode(const std::string& scenario);
/// ehb-failsafe's pedal stroke [m] at t [s] (the driver brakes, keeps braking through
/// the fault, and releases).
double ehb_failsafe_pedal_stroke(double t);
/// ehb-failsafe: the pedal is back at rest from this instant on [s].
double ehb_failsafe_release_time();

/// What the scripted controller fault does to one command at sample time t [s]:
/// false: no command is sent; else `torque` and `fault` are what goes out.
bool ehb_inject_controller_fault(const EhbModeScenarioParams& p, const std::string& scenario,
                                 double t, double& torque, bool& fault);

/// The simulator's pedal-feel curve: the push-rod force [N] the driver needs to hold
/// the rod at `push_rod_stroke` [m] in brake-by-wire at rest (pedal-cylinder return
/// spring plus the simulator spring through the pedal fluid, A_c/A_s).
double ehb_simulator_rod_force(const plant::EhbParams<double>& plant, double push_rod_stroke);

/// ehb-failsafe's figures, accumulated one tick at a time by `ehctl sim` and the HIL
/// plant node: ticks from the first unhealthy command to backup (its last entry); the largest relative
/// deviation of p_m from the backup relation at the driver's push-rod force
/// (plant/ehb_backup_relation.hpp: the unboosted brake, force → pressure) while the
/// driver brakes (from backup_settle_time after the switch until the release begins,
/// where the relation gives at least 0.5 MPa); the largest p_m from 300 ms after the
/// release on. The force, not the stroke: the fluid the simulator took before the
/// fault stays behind its closed valve, so the pedal sits deeper than the stroke
/// relation says, while force → pressure is the circuit's statics whatever the history.
class EhbFailSafeScoring {
 public:
  EhbFailSafeScoring(const plant::EhbParams<double>& plant, const EhbModeScenarioParams& p);
  /// Tick k at t [s]: the supervisor's verdict, the driver's push-rod force [N] and p_m [Pa].
  void add(std::int64_t k, double t, plant::EhbCommandHealth health, bool backup,
           double push_rod_force_n, double master_pressure_pa);
  /// The backup relation: settled p_m [Pa] for a push-rod force [N] (a table of the
  /// relation, interpolated: allocation-free per tick).
  double backup_pressure(double push_rod_force_n) const;
  double ticks_to_backup() const;            ///< NaN: never went to backup
  double backup_pressure_error_pct() const;  ///< NaN: no backup sample while braking
  double residual_pressure_mpa() const;      ///< NaN: the run ended too early
  std::int64_t backup_ticks() const { return backup_ticks_; }
  /// The three as JSON keys: ticks_to_backup, backup_pressure_error_pct, residual_pressure_mpa.
  std::vector<EhbNamedMetric> metrics() const;

 private:
  std::vector<double> force_n_, pressure_pa_;  // the relation, force increasing
  double settle_s_ = 0;
  std::int64_t first_unhealthy_ = -1, trip_tick_ = -1, backup_ticks_ = 0;
  double trip_time_ = 0, ticks_to_backup_ = 0;
  bool backup_ = false;
  double max_rel_error_ = -1, residual_ = -1;
};

/// Runs ehb-boost, ehb-regen or ehb-failsafe (options.scenario). Throws
/// cli::InputError (exit 2) for invalid parameters.
EhbRunResult run_ehb_mode_scenario(const EhbScenarioOptions& options);
/// The same, with the mode scenarios' own trace (reproduce's plots).
EhbModeRunResult run_ehb_mode_scenario_traced(const EhbScenarioOptions& options);

}  // namespace ehctl::sim
