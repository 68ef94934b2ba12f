#pragma once
// Offline closed-loop EHS scenarios of `ehctl sim` (docs/interfaces.md): the plant in double
// with the DAQ emulation, the force controller on double or float.
#include <cstdint>
#include <string>
#include <vector>

#include "ehctl/control/ehs_force_controller.hpp"
#include "ehctl/friction/lugre.hpp"
#include "ehctl/metrics.hpp"
#include "ehctl/plant/ehs_params.hpp"
#include "ehctl/plant/ehs_plant.hpp"
#include "ehctl/plant/ehs_sensors.hpp"
#include "sim/ehb_scenario.hpp"  // sim::Scalar

namespace ehctl::sim {

struct EhsScenarioOptions {
  std::string scenario = "ehs-sine";  // ehs-sine | ehs-square
  std::uint64_t seed = 1;
  Scalar scalar = Scalar::kDouble;
  plant::EhsParams<double> plant{};
  friction::LugreParams<double> plant_friction{};  // the plant's TRUE friction (Table 2)
  double friction_scale = 1.0;                     // multiplies the true friction only
  plant::EhsSensorParams<double> sensors{};
  // Gains and the controllers' model of the rig (area, SMC model) of the DEFAULT plant;
  // cli::EhsParameters::scenario_options() re-derives the model from `plant` as set
  // (Params::set_plant_model). Code that edits `plant` here should do the same.
  control::EhsForceController<double>::Params controller =
      control::EhsForceController<double>::Params::from_plant(plant::EhsParams<double>{});
  double low_n = 300, high_n = 3000, period_s = 6;  // paper B §5
  double duration_s = 12;                           // two periods (paper B gives none)
};

struct EhsTrace {
  std::vector<double> t_s, force_command_n, load_cell_n, spring_force_n, pressure_force_n,
      friction_n, friction_estimate_n, valve_command, spool, position_m, velocity_m_s,
      velocity_estimate_m_s, p1_pa, p2_pa, supply_pa;
  std::vector<int> fault;
};

/// NaN only where undefined: error_at_max_force_n when the run never came to a maximum
/// of the command (a HIL run shorter than half a period; `max_force_reached` false).
struct EhsMetrics {
  double rmse_n, error_at_max_force_n, max_abs_error_n;
  bool max_force_reached = true;
};

struct EhsRunResult {
  EhsTrace trace;
  EhsMetrics metrics;
};

inline constexpr double kEhsTick = 1e-3;  // the control computer's period [s]

const std::vector<std::string>& ehs_scenarios();
bool is_ehs_scenario(const std::string& name);
/// Force command of a scenario at t [s] and its rate [N/s].
double ehs_force_command(const EhsScenarioOptions& o, double t, double* rate = nullptr);

/// Runs one scenario. Throws InputError (exit 2) for invalid parameters.
EhsRunResult run_ehs_scenario(const EhsScenarioOptions& options);

/// Ticks of a scenario after t = 0: it samples at k·kEhsTick for k = 0..n (n + 1
/// samples) and steps the plant between them.
std::int64_t ehs_scenario_ticks(const EhsScenarioOptions& options);

/// The metrics of a scenario, accumulated one sample at a time: the force command at
/// t_k against the load cell's reading at t_k. `ehctl sim` and the HIL plant node
/// both use it.
class EhsMetricsAccumulator {
 public:
  explicit EhsMetricsAccumulator(const EhsScenarioOptions& options);
  void add(double t, double force_command_n, double load_cell_n);
  EhsMetrics metrics() const;

 private:
  std::string scenario_;
  double period_s_;
  metrics::ErrorStatistics<double> all_, at_max_;
};

/// The control computer's force controller on T (double or float), built from the
/// double parameters; throws InputError for invalid sensor or controller parameters.
template <typename T>
control::EhsForceController<T> make_ehs_controller(const EhsScenarioOptions& options);

/// The controller's input for one DAQ sample, cast to the controller's scalar.
template <typename T>
typename control::EhsForceController<T>::Input ehs_controller_input(
    double force_command_n, double force_command_rate_n_s,
    const plant::EhsMeasurement<double>& m) {
  typename control::EhsForceController<T>::Input in;
  in.force_command = T(force_command_n);
  in.force_command_rate = T(force_command_rate_n_s);
  in.p1 = T(m.p1);
  in.p2 = T(m.p2);
  in.supply_pressure = T(m.supply_pressure);
  in.position = T(m.position);
  return in;
}

/// The plant's true friction with the mismatch scale (friction/scaled_friction.hpp).
friction::LugreParams<double> scaled_lugre(friction::LugreParams<double> p, double scale);
/// The EHS plant with its true friction; throws InputError for invalid parameters.
plant::EhsPlant<double> make_ehs_plant(const plant::EhsParams<double>& params,
                                       const friction::LugreParams<double>& truth, double scale);
/// Throws InputError "what.field: rule".
[[noreturn]] void bad_input(const std::string& what, const Status& s);

/// A plant's controller (one library class, as the EHS's and the DC motor's) built from
/// the scenario's controller parameters cast to its scalar; throws InputError for
/// invalid sensors or controller parameters.
template <typename Controller, typename Scenario>
Controller make_checked_controller(const Scenario& o) {
  if (const Status s = o.sensors.validate(); !s) bad_input("sensors", s);
  if (const Status s = o.controller.validate(); !s) bad_input("controller", s);
  Controller controller(field_cast<typename Controller::Params>(o.controller));
  if (const Status s = controller.status(); !s) bad_input("controller", s);
  return controller;
}

}  // namespace ehctl::sim
