// Must be caught by check_image.py: its controller step does double arithmetic
// (software routines on a single-precision FPU).
#include <cstdint>

volatile float g_in = 1.5f, g_out;

extern "C" __attribute__((noinline)) void ecu_controller_step() {
  const double x = static_cast<double>(g_in);
  g_out = static_cast<float>(x * 1.0000001 + 0.5);
}

int main() {
  for (;;) ecu_controller_step();
}
