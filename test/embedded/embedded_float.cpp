// Compiled with -fno-exceptions -fno-rtti -Werror and EIGEN_NO_MALLOC (see the top
// CMakeLists): every real-time class is instantiated for float, as on an ECU.
#include "ehctl/ehctl.hpp"

template class ehctl::friction::CoulombViscous<float>;
template class ehctl::friction::Tustin<float>;
template class ehctl::friction::FourLine<float>;
template class ehctl::friction::Lugre<float>;
template class ehctl::friction::LugreSteady<float>;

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
