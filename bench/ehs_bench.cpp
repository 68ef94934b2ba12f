// EHS costs: one 1 ms tick of the valve-cylinder plant with the fast integrator
// (Rosenbrock, its default sub-step count) and with the RK4 reference (20 sub-steps),
// and the real-time factor of a closed loop on paper B's sine command (plant + DAQ +
// PID chain, 12 s = 12000 ticks) with each. Medians: bench/plant_tick.sh.
#include <benchmark/benchmark.h>

#include <cmath>

#include "ehctl/control/ehs_force_controller.hpp"
#include "ehctl/plant/ehs_plant.hpp"
#include "ehctl/plant/ehs_sensors.hpp"

namespace {

using ehctl::IntegrationMethod;
using Chain = ehctl::control::EhsForceController<double>;

ehctl::plant::EhsPlant<double> make_plant(IntegrationMethod method) {
  ehctl::plant::EhsParams<double> params;
  params.integration.method = method;
  return ehctl::plant::EhsPlant<double>(params);
}

// Valve command ±10 % at 2 Hz from the 1650 N equilibrium: the chambers fill and
// empty, the piston works the spring and the relief valve cracks on each swing.
void plant_tick(benchmark::State& state, IntegrationMethod method) {
  const auto plant = make_plant(method);
  auto s = plant.equilibrium_state(1650.0);
  int k = 0;
  for (auto _ : state) {
    plant.step(s, 0.1 * std::sin(++k * 2e-3 * M_PI * 2.0), 1e-3);
    benchmark::DoNotOptimize(s.p1);
  }
}
void BM_PlantTick(benchmark::State& state) { plant_tick(state, IntegrationMethod::kRosenbrock); }
void BM_PlantTickReference(benchmark::State& state) { plant_tick(state, IntegrationMethod::kRk4); }
BENCHMARK(BM_PlantTick);
BENCHMARK(BM_PlantTickReference);

// 300..3000 N sine, period 6 s (paper B §5), 12 s; real-time factor = simulated time
// over wall time.
void sine_scenario(benchmark::State& state, IntegrationMethod method) {
  const auto plant = make_plant(method);
  const Chain chain(Chain::Params::from_plant(plant.params()));
  for (auto _ : state) {
    ehctl::plant::EhsSensors<double> sensors({}, 1);
    auto s = plant.equilibrium_state(300.0);
    auto cs = chain.initial_state();
    for (int k = 0; k < 12000; ++k) {
      const double t = k * 1e-3, w = 2.0 * M_PI / 6.0;
      const auto m = sensors.sample(s, plant.spring_force(s));
      Chain::Input in;
      in.force_command = 1650.0 - 1350.0 * std::cos(w * t);
      in.force_command_rate = 1350.0 * w * std::sin(w * t);
      in.p1 = m.p1;
      in.p2 = m.p2;
      in.supply_pressure = m.supply_pressure;
      in.position = m.position;
      in.dt = 1e-3;
      plant.step(s, chain.step(cs, in).command, 1e-3);
    }
    benchmark::DoNotOptimize(s.p1);
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(12.0 * double(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_SineScenarioRealTimeFactor(benchmark::State& state) {
  sine_scenario(state, IntegrationMethod::kRosenbrock);
}
void BM_SineScenarioRealTimeFactorReference(benchmark::State& state) {
  sine_scenario(state, IntegrationMethod::kRk4);
}
BENCHMARK(BM_SineScenarioRealTimeFactor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SineScenarioRealTimeFactorReference)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
