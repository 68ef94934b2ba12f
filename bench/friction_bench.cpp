// ns per step of every friction model, double and float: one benchmark iteration is
// one control tick, `force(state, v_k)` followed by `step(state, v_k, 1 ms)`, as a
// compensator or a plant calls it.
//
// The velocity sequence is a 1 kHz piston trajectory (4.096 s, then it repeats):
// a 0.5 Hz sine of 0.05 m/s amplitude with superposed 7 Hz ripple, clipped to zero in
// a dead band so that it has reversals and stick phases, i.e. the branch switches and
// the near-zero Stribeck region a real run visits. Precomputed, so the benchmark
// measures the model and not the signal generator.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "ehctl/friction/friction.hpp"

namespace {

constexpr std::size_t kSamples = 4096;  // power of two: the index wraps with a mask
constexpr double kDt = 1e-3;            // s

template <typename T>
std::vector<T> velocity_sequence() {
  std::vector<T> v(kSamples);
  const double pi = 3.14159265358979323846;
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double t = static_cast<double>(k) * kDt;
    double vk = 0.05 * std::sin(2 * pi * 0.5 * t) + 0.004 * std::sin(2 * pi * 7.0 * t);
    if (std::abs(vk) < 0.006) vk = 0.0;  // stick phase around each reversal
    v[k] = static_cast<T>(vk);
  }
  return v;
}

// One iteration = one tick, so the reported time per iteration is ns per step.
template <typename Model>
void BM_FrictionStep(benchmark::State& bench, const Model& model) {
  using T = typename Model::Scalar;
  const std::vector<T> velocity = velocity_sequence<T>();
  auto state = model.initial_state();
  const T dt = static_cast<T>(kDt);
  std::size_t k = 0;
  for (auto _ : bench) {
    const T v = velocity[k];
    T force = model.force(state, v);
    model.step(state, v, dt);
    benchmark::DoNotOptimize(force);
    benchmark::DoNotOptimize(state);
    k = (k + 1) & (kSamples - 1);
  }
  bench.SetItemsProcessed(static_cast<int64_t>(bench.iterations()));
}

template <typename T>
ehctl::friction::Tustin<T> gaussian_tustin() {
  typename ehctl::friction::Tustin<T>::Params p;
  p.shape = ehctl::friction::StribeckShape::kGaussian;
  return ehctl::friction::Tustin<T>(p);
}

}  // namespace

using namespace ehctl::friction;

// Default parameters everywhere (paper B Table 2 and what derives from it).
BENCHMARK_CAPTURE(BM_FrictionStep, coulomb_viscous/double, CoulombViscousd{});
BENCHMARK_CAPTURE(BM_FrictionStep, coulomb_viscous/float, CoulombViscousf{});
BENCHMARK_CAPTURE(BM_FrictionStep, tustin_exponential/double, Tustind{});
BENCHMARK_CAPTURE(BM_FrictionStep, tustin_exponential/float, Tustinf{});
BENCHMARK_CAPTURE(BM_FrictionStep, tustin_gaussian/double, gaussian_tustin<double>());
BENCHMARK_CAPTURE(BM_FrictionStep, tustin_gaussian/float, gaussian_tustin<float>());
BENCHMARK_CAPTURE(BM_FrictionStep, four_line/double, FourLined{});
BENCHMARK_CAPTURE(BM_FrictionStep, four_line/float, FourLinef{});
BENCHMARK_CAPTURE(BM_FrictionStep, lugre_steady/double, LugreSteadyd{});
BENCHMARK_CAPTURE(BM_FrictionStep, lugre_steady/float, LugreSteadyf{});
BENCHMARK_CAPTURE(BM_FrictionStep, lugre/double, Lugred{});
BENCHMARK_CAPTURE(BM_FrictionStep, lugre/float, Lugref{});

BENCHMARK_MAIN();
