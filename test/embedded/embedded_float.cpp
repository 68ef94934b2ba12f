// Compiled with -fno-exceptions -fno-rtti -Werror (test/CMakeLists.txt): every
// real-time class is instantiated for float, as on an ECU.
#include "ehctl/ehctl.hpp"

template class ehctl::friction::CoulombViscous<float>;
template class ehctl::friction::Tustin<float>;
template class ehctl::friction::FourLine<float>;
template class ehctl::friction::Lugre<float>;
template class ehctl::friction::LugreSteady<float>;

// The identification fits (ehctl/identification/, pulled in by ehctl.hpp) are only
// included, not instantiated: they are setup-time code on dynamic Eigen matrices and
// std::vector, never called per step. Including them still proves that their
// headers compile without exceptions or RTTI.

// A per-step loop as an ECU task would run it, so the step paths are compiled too.
extern "C" float ehctl_embedded_friction_task(const float* velocity, int n, float dt) {
  const ehctl::friction::Lugref lugre;
  auto state = lugre.initial_state();
  float sum = 0.0f;
  for (int k = 0; k < n; ++k) {
    sum += lugre.force(state, velocity[k]);
    lugre.step(state, velocity[k], dt);
  }
  return sum + ehctl::signed_sqrt(sum, 1.0f) + ehctl::sat(sum, 2.0f);
}

// Estimation, pressure map, reference profiles and metrics (issue 3), for float.
#include "ehctl/control/pressure_map.hpp"
#include "ehctl/estimation/estimation.hpp"
#include "ehctl/metrics.hpp"
#include "ehctl/reference/reference.hpp"

template class ehctl::estimation::KalmanFilter<float, 2, 1, 1>;
template class ehctl::estimation::SteadyStateKalmanFilter<float, 2, 1, 1>;
template class ehctl::estimation::PedalStrokeFilter<float>;
template class ehctl::estimation::SteadyStatePedalStrokeFilter<float>;
template class ehctl::control::PressureMap<float>;
template struct ehctl::reference::Step<float>;
template struct ehctl::reference::Staircase<float>;
template struct ehctl::reference::RectangularPulse<float>;
template struct ehctl::reference::Sine<float>;
template struct ehctl::reference::Square<float>;
template struct ehctl::reference::PedalProfile<float, 11>;
template class ehctl::metrics::RmsError<float>;
template class ehctl::metrics::ErrorStatistics<float>;
template class ehctl::metrics::StepResponseMetrics<float>;
template class ehctl::metrics::StepSequenceMetrics<float, 6>;

// Pedal sample → filtered stroke → desired pressure, as the ECU's 1 kHz task does.
extern "C" float ehctl_embedded_pedal_task(const float* pedal_stroke, int n) {
  const ehctl::estimation::SteadyStatePedalStrokeFilterf filter;
  const ehctl::estimation::PedalStrokeFilterf tv_filter;
  const ehctl::control::PressureMapf map;
  auto state = filter.initial_state();
  auto tv_state = tv_filter.initial_state();
  float sum = 0.0f;
  for (int k = 0; k < n; ++k) {
    filter.step(state, pedal_stroke[k]);
    tv_filter.step(tv_state, pedal_stroke[k]);
    sum += map.pressure(filter.stroke(state)) + tv_filter.stroke(tv_state);
  }
  return sum;
}

// Mamdani fuzzy engine and the two-module friction controller (issue 4), for float.
#include "ehctl/control/fuzzy_friction_controller.hpp"

template class ehctl::control::fuzzy::Term<float>;
template struct ehctl::control::fuzzy::Variable<float, 7>;
template struct ehctl::control::fuzzy::Rule<float, 2, 1>;
template struct ehctl::control::fuzzy::ImpliedTerm<float>;
template class ehctl::control::fuzzy::Engine<float, 2, 1, 7, 49>;
template class ehctl::control::fuzzy::PartitionEngine<float, 7>;
template class ehctl::control::FuzzyFrictionController<float>;

// A 1 kHz force-control tick: force error and friction estimate in, valve command out.
extern "C" float ehctl_embedded_fuzzy_task(const float* force_error, const float* friction,
                                           int n, float dt) {
  const ehctl::control::FuzzyFrictionControllerf controller;
  auto state = controller.initial_state();
  float sum = 0.0f;
  for (int k = 0; k < n; ++k) sum += controller.step(state, {force_error[k], friction[k], dt}).command;
  return sum;
}

// EHB plant, sensors, PID, sliding-mode controller, the fuzzy controller on the EHB and
// the ECU chain (issues 3, 4), for float: the chain is what paper A's DSP runs each
// millisecond.
#include "ehctl/control/ehb_fuzzy_pressure.hpp"
#include "ehctl/control/ehb_pressure_controller.hpp"
#include "ehctl/control/pid.hpp"
#include "ehctl/control/sliding_mode.hpp"
#include "ehctl/plant/ehb_plant.hpp"
#include "ehctl/plant/ehb_sensors.hpp"

template class ehctl::control::Pid<float>;
template class ehctl::control::SlidingModePressureController<float>;
template class ehctl::control::EhbPressureController<float>;
template class ehctl::control::EhbFuzzyPressure<float>;
template class ehctl::plant::EhbPlant<float>;
template class ehctl::plant::EhbSensors<float>;

// `controller`: 0 sliding mode, 1 PID, 2 paper B's two-module fuzzy (EhbControllerType).
extern "C" float ehctl_embedded_ehb_task(const float* pedal_angle, const long long* counts,
                                         const float* pressure, int n, int controller) {
  using Chain = ehctl::control::EhbPressureController<float>;
  auto params = Chain::Params::from_plant(ehctl::plant::EhbParams<float>{},
                                          ehctl::plant::EhbSensorParams<float>{});
  params.controller = static_cast<ehctl::control::EhbControllerType>(controller);
  const Chain chain(params);
  auto state = chain.initial_state();
  float sum = 0.0f;
  for (int k = 0; k < n; ++k) {
    Chain::Input in;
    in.source = ehctl::control::EhbRequestSource::kPedal;
    in.pedal_angle = pedal_angle[k];
    in.encoder_counts = counts[k];
    in.master_pressure = pressure[k];
    sum += chain.step(state, in).command;
  }
  return sum;
}

// EHS plant, sensors and the force-control chain (PID / fuzzy / SMC with LuGre
// compensation, paper B), for float.
#include "ehctl/control/ehs_force_controller.hpp"
#include "ehctl/control/ehs_force_smc.hpp"
#include "ehctl/plant/ehs_plant.hpp"
#include "ehctl/plant/ehs_sensors.hpp"

template class ehctl::plant::EhsPlant<float>;
template class ehctl::plant::EhsSensors<float>;
template class ehctl::control::EhsForceSmc<float>;
template class ehctl::control::EhsForceController<float>;

template <typename Chain>
float run_ehs(const Chain& chain, const float* p1, const float* p2, const float* position, int n) {
  auto state = chain.initial_state();
  float sum = 0.0f;
  for (int k = 0; k < n; ++k) {
    typename Chain::Input in;
    in.force_command = 3000.0f;
    in.p1 = p1[k];
    in.p2 = p2[k];
    in.supply_pressure = 10e6f;
    in.position = position[k];
    in.dt = 1e-3f;
    sum += chain.step(state, in).command;
  }
  return sum;
}

// The host's chain, and the one an ECU image runs: the fuzzy modules from tables
// computed elsewhere (here: read out of the host chain's engines).
extern "C" float ehctl_embedded_ehs_task(const float* p1, const float* p2, const float* position,
                                         int n) {
  using Chain = ehctl::control::EhsForceController<float>;
  const Chain chain(Chain::Params::from_plant(ehctl::plant::EhsParams<float>{}));
  using Module = ehctl::control::fuzzy::PartitionEngine<float, 7>;
  Module::Tables friction, pd;
  if (!Module::tables_of(chain.fuzzy().friction_module(), friction) ||
      !Module::tables_of(chain.fuzzy().pd_module(), pd))
    return 0.0f;
  auto fuzzy = chain.params();
  fuzzy.type = ehctl::control::EhsControllerType::kFuzzy;
  const ehctl::control::CompiledEhsForceController<float> compiled(fuzzy, friction, pd);
  return run_ehs(chain, p1, p2, position, n) + run_ehs(compiled, p1, p2, position, n);
}

#include "ehctl/plant/ehb_control_model.hpp"
template class ehctl::plant::EhbControlModel<float>;

// The CAN receive path of the brake ECU (issue 14), for float.
template class ehctl::can::BrakeRequestFallback<float>;
extern "C" float ehctl_embedded_can_task(const unsigned char* frame, unsigned char dlc,
                                         long long now_us) {
  static ehctl::can::E2eReceiver receiver(ehctl::can::E2eConfig{0x0101, 8, 2, 50000});
  static ehctl::can::BrakeRequestFallback<float> fallback;
  if (ehctl::can::usable(receiver.check(frame, dlc, now_us))) fallback.request(frame[2] * 1e5f);
  return fallback.update(now_us, receiver.timed_out(now_us));
}

// The fail-safe supervisor, the booster and blending laws, and the vehicle (issue 11).
template class ehctl::plant::EhbFailSafe<float>;
template class ehctl::control::EhbBooster<float>;
template class ehctl::vehicle::LongitudinalVehicle<float>;
template class ehctl::vehicle::RegenLimit<float>;
template ehctl::control::BrakeSplit<float> ehctl::control::blend_brakes<float>(float, float, float);

// The DC-motor servo: plant, sensors and its cascaded position controller, for float.
#include "ehctl/control/dcm_controller.hpp"
#include "ehctl/plant/dcm_plant.hpp"
#include "ehctl/plant/dcm_sensors.hpp"

template class ehctl::plant::DcmPlant<float>;
template class ehctl::plant::DcmSensors<float>;
template class ehctl::control::DcmPositionController<float>;

// A 1 kHz servo tick: encoder angle and current in, bridge voltage out.
extern "C" float ehctl_embedded_dcm_task(const float* angle, const float* current, int n) {
  using Servo = ehctl::control::DcmPositionController<float>;
  const Servo servo(Servo::Params::from_plant(ehctl::plant::DcmParams<float>{}));
  auto state = servo.initial_state();
  float sum = 0.0f;
  for (int k = 0; k < n; ++k) sum += servo.step(state, {1.0f, angle[k], current[k], 1e-3f}).command;
  return sum;
}
