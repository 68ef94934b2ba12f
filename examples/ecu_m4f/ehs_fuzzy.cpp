// Image `ehs_fuzzy`: paper B's two-module fuzzy force controller with the steady LuGre
// friction estimate and the command-rate feed-forward (EhsForceController on float),
// its fuzzy modules run from the calibration's precomputed tables
// (CompiledEhsForceController), so neither the fuzzy engine nor its setup is linked.
#include "board.hpp"
#include "ecu_image.hpp"
#include "ehs_calibration.hpp"

namespace {

using Controller = ehctl::control::CompiledEhsForceController<float>;
using ehctl::pil::EhsSample;
using ehctl::pil::Reply;

// In flash: the controller copies its tables from here, nothing is computed at boot.
constexpr auto kCalibration = ehs_calibration::calibration<Controller>();
const Controller g_controller(kCalibration.params, kCalibration.friction_module,
                              kCalibration.pd_module);
Controller::State g_state{};
bool g_ok = false;

}  // namespace

/// The controller-facing function of this image (see ehb_smc.cpp).
extern "C" __attribute__((noinline)) void ecu_controller_step(const EhsSample& s, Reply& r) {
  Controller::Input in;
  in.force_command = s.force_command;
  in.force_command_rate = s.force_command_rate;
  in.p1 = s.p1;
  in.p2 = s.p2;
  in.supply_pressure = s.supply_pressure;
  in.position = s.position;
  in.dt = kCalibration.sample_time;
  const std::uint32_t start = board::counter();
  __asm volatile("" ::: "memory");
  const Controller::Output out = g_controller.step(g_state, in);
  __asm volatile("" ::: "memory");
  r.step_counts = board::counts_between(start, board::counter());
  r.command = out.command;
  r.value = out.pressure_force;
  r.estimate = out.estimate;
  r.fault = out.fault ? 1 : 0;
}

namespace ecu {

const ImageInfo& image_info() {
  static constexpr ImageInfo info{ehctl::pil::Image::kEhsFuzzy, ehctl::pil::FrameType::kEhsSample,
                                  ehctl::pil::FrameType::kEhsReply,
                                  ehs_calibration::kCalibrationId};
  return info;
}

bool image_start() {
  g_ok = static_cast<bool>(g_controller.status());
  g_state = g_controller.initial_state();
  return g_ok;
}

bool image_step(const std::uint8_t* payload, std::size_t size, Reply& r) {
  return answer_sample<EhsSample>(payload, size, g_ok, r, ecu_controller_step);
}

}  // namespace ecu
