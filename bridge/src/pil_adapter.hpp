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
  /// `auth`: the run's key, as controller_node's (disabled: --no-auth).
  PilEhbNode(LcmInterface& lcm, const sim::EhbScenarioOptions& options, PilLink& link,
             const MessageAuth& auth);
  PilStepStats& stats() { return stats_; }

 private:
  void compute(const EhbSensorsMessage& m, EhbCommandMessage& cmd);
  sim::EhbScenarioOptions options_;
  PilLink& link_;
  PilStepStats stats_;
  float last_pressure_desired_ = 0, last_friction_estimate_ = 0;
};

class PilEhsNode final : public ControllerLoop {
 public:
  PilEhsNode(LcmInterface& lcm, const sim::EhsScenarioOptions& options, PilLink& link,
             const MessageAuth& auth);
  PilStepStats& stats() { return stats_; }

 private:
  void compute(const EhsSensorsMessage& m, EhsCommandMessage& cmd);
  sim::EhsScenarioOptions options_;
  PilLink& link_;
  PilStepStats stats_;
  float last_pressure_force_ = 0, last_friction_estimate_ = 0;
};

}  // namespace ehctl::bridge
