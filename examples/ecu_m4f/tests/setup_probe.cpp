// Must be caught by check_image.py: the EHS fuzzy controller built at boot from its
// parameters (the fuzzy engines compiled there, their centroid tables set up in
// double), as the ehs_fuzzy image did before it took the calibration's tables. Its
// step is float only: the image-wide checks (double routines, setup code) must see it.
#include "ehs_calibration.hpp"

namespace {

using Controller = ehctl::control::EhsForceController<float>;

const Controller g_controller(ehs_calibration::calibration<Controller>().params);
Controller::State g_state{};
volatile float g_force_command = 100.f, g_command;

}  // namespace

extern "C" __attribute__((noinline)) void ecu_controller_step() {
  Controller::Input in;
  in.force_command = g_force_command;
  in.dt = 1e-3f;
  g_command = g_controller.step(g_state, in).command;
}

int main() {
  for (;;) ecu_controller_step();
}
