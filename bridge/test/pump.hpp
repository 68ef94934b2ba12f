#pragma once
// Hands every message waiting on an in-process bus (memq://, FakeBus) to its handlers,
// including the ones those handlers publish, until none is left.
#include "lcm_interface.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge::test {

inline void pump(LcmInterface& lcm) {
  while (lcm.handle_until(monotonic_ns()) > 0) {
  }
}

}  // namespace ehctl::bridge::test
