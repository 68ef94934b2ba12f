#pragma once
/// @file
/// pil_adapter's nodes: the controller side of the LCM bridge (the same channels,
/// messages, sequence checks, status and range checks as controller_node), with the
/// controller step done by the ECU image under QEMU over its serial link. The LCM
/// types meet the link's frames in one place each (to_sample / to_command in
/// pil_adapter.cpp).
#include <cstdint>
#include <vector>

#include "controller_node.hpp"
#include "ehs_controller_node.hpp"
#include "pil_link_host.hpp"

namespace ehctl::bridge {

/// What the image reported over the run.
struct PilStepStats {
  std::vector<double> instructions;  ///< per controller step (reserved up front)
  std::uint32_t stack_used_max = 0;  ///< bytes
  PilStepStats() { instructions.reserve(1 << 20); }
  void add(const pil::Reply& r, double instructions_per_count);
};

class PilEhbNode final : public ControllerLoop {
 public:
  PilEhbNode(LcmInterface& lcm, const sim::EhbScenarioOptions& options, PilLink& link);
  PilStepStats& stats() { return stats_; }

 private:
  void compute(const ehctl_lcm::lcmt_ehctl_sensors& m, ehctl_lcm::lcmt_ehctl_actuator_command& cmd);
  sim::EhbScenarioOptions options_;
  PilLink& link_;
  PilStepStats stats_;
  float last_pressure_desired_ = 0, last_friction_estimate_ = 0;
};

class PilEhsNode final : public ControllerLoop {
 public:
  PilEhsNode(LcmInterface& lcm, const sim::EhsScenarioOptions& options, PilLink& link);
  PilStepStats& stats() { return stats_; }

 private:
  void compute(const ehctl_lcm::lcmt_ehctl_ehs_sensors& m, ehctl_lcm::lcmt_ehctl_ehs_command& cmd);
  sim::EhsScenarioOptions options_;
  PilLink& link_;
  PilStepStats stats_;
  float last_pressure_force_ = 0, last_friction_estimate_ = 0;
};

}  // namespace ehctl::bridge
