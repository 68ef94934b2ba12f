// EHB costs: one controller step of the ECU chain (pedal filter + map + SMC + four-line
// compensation) on double and float, one 1 ms tick of the full plant (Rosenbrock, and
// the 50-sub-step RK4 reference), and the real-time factor of a whole ehb-pedal run
// (plant + DAQ + chain) with each. Medians: bench/plant_tick.sh.
#include <benchmark/benchmark.h>

#include <cmath>

#include "ehctl/control/ehb_pressure_controller.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "ehctl/plant/ehb_sensors.hpp"
#include "ehctl/reference/pedal_profile.hpp"

namespace {

using ehctl::control::EhbPressureController;
using ehctl::control::EhbRequestSource;

template <typename T>
void BM_ControllerStep(benchmark::State& state) {
  const EhbPressureController<T> chain(
      EhbPressureController<T>::Params::from_plant(ehctl::plant::EhbParams<T>{}));
  auto s = chain.initial_state();
  typename EhbPressureController<T>::Input in;
  in.source = EhbRequestSource::kPedal;
  std::int64_t k = 0;
  for (auto _ : state) {
    // A moving pedal, encoder and pressure so every branch of the chain does work.
    // 50 ± 30 mm of pad stroke on the default 0.25 m pedal arm.
    in.pedal_angle = T(0.2) + T(0.12) * std::sin(T(k % 6283) * T(1e-3));
    in.encoder_counts = 8000 + (k % 400);
    in.master_pressure = T(3e6) + T(1e3) * T(k % 17);
    benchmark::DoNotOptimize(chain.step(s, in).command);
    ++k;
  }
}
BENCHMARK(BM_ControllerStep<double>);
BENCHMARK(BM_ControllerStep<float>);

// One 1 ms tick of the plant with the fast integrator (Rosenbrock, the default
// sub-step count) and with the RK4 reference (50 sub-steps), on the same input: a
// torque swinging 0.6..1.4 N·m over 0.6 s, so the piston moves and the pressures
// work (about 5-11 MPa).
void plant_tick(benchmark::State& state, ehctl::IntegrationMethod method, int substeps = 0) {
  ehctl::plant::EhbParams<double> params;
  params.integration.method = method;
  if (substeps > 0 && method == ehctl::IntegrationMethod::kRk4) params.substeps = substeps;
  if (substeps > 0 && method != ehctl::IntegrationMethod::kRk4)
    params.integration.rosenbrock_substeps = substeps;
  const ehctl::plant::EhbPlant<double> plant(params);
  auto s = plant.initial_state();
  int k = 0;
  for (auto _ : state) {
    ehctl::plant::EhbInput<double> in;
    in.motor_torque = 1.0 + 0.4 * std::sin(++k * 1e-2);
    plant.step(s, in, 1e-3);
    benchmark::DoNotOptimize(s.master_pressure);
  }
}
void BM_PlantTick(benchmark::State& state) {
  plant_tick(state, ehctl::IntegrationMethod::kRosenbrock);
}
void BM_PlantTickReference(benchmark::State& state) {
  plant_tick(state, ehctl::IntegrationMethod::kRk4);
}
BENCHMARK(BM_PlantTick);
BENCHMARK(BM_PlantTickReference);

// Each integrator's tick against its sub-step count: the slope is what one sub-step
// costs (RK4: 4 derivative evaluations; Rosenbrock: 2 and two solves; both with the
// sub-step's bookkeeping), the intercept what a tick costs besides (docs/integration.md,
// "Cost"). RK4 below 25 sub-steps is past its stability limit on the nut contact.
void BM_PlantTickRk4Substeps(benchmark::State& state) {
  plant_tick(state, ehctl::IntegrationMethod::kRk4, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_PlantTickRk4Substeps)->Arg(25)->Arg(50)->Arg(100);
void BM_PlantTickRosenbrockSubsteps(benchmark::State& state) {
  plant_tick(state, ehctl::IntegrationMethod::kRosenbrock, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_PlantTickRosenbrockSubsteps)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(32);

// One ehb-pedal run (4.5 s simulated = 4500 ticks); the real-time factor is simulated
// time over wall time, reported as a counter.
void pedal_scenario(benchmark::State& state, ehctl::IntegrationMethod method) {
  const auto profile = ehctl::reference::paper_a_pedal_profile<double>();
  ehctl::plant::EhbParams<double> params;
  params.integration.method = method;
  for (auto _ : state) {
    const ehctl::plant::EhbPlant<double> plant(params);
    ehctl::plant::EhbSensors<double> sensors({}, 1);
    const EhbPressureController<float> chain(
        EhbPressureController<float>::Params::from_plant(ehctl::plant::EhbParams<float>{}));
    auto ps = plant.initial_state();
    auto cs = chain.initial_state();
    for (int k = 0; k < 4500; ++k) {
      const double pedal = profile.value(k * 1e-3);
      const auto m = sensors.sample(ps, pedal, 1);
      EhbPressureController<float>::Input in;
      in.source = EhbRequestSource::kPedal;
      in.pedal_angle = float(m.pedal_angle);
      in.encoder_counts = m.encoder_counts;
      in.master_pressure = float(m.master_pressure);
      ehctl::plant::EhbInput<double> u;
      u.motor_torque = chain.step(cs, in).command;
      u.push_rod_stroke = pedal / 3.4;
      plant.step(ps, u, 1e-3);
    }
    benchmark::DoNotOptimize(ps.master_pressure);
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(4.5 * double(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_PedalScenarioRealTimeFactor(benchmark::State& state) {
  pedal_scenario(state, ehctl::IntegrationMethod::kRosenbrock);
}
void BM_PedalScenarioRealTimeFactorReference(benchmark::State& state) {
  pedal_scenario(state, ehctl::IntegrationMethod::kRk4);
}
BENCHMARK(BM_PedalScenarioRealTimeFactor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PedalScenarioRealTimeFactorReference)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
