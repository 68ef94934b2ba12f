#pragma once
/// @file
/// The EHB controller node's side of the vehicle CAN bus, over LCM: raw frames
/// (lcmt_ehb_can_frame) arrive on EHCTL_CAN_RX and leave on EHCTL_CAN_TX, so the node
/// needs no CAN driver (ehctl-can-gateway puts them on a real or emulated bus).
///
/// Receives BrakeRequest (bridge/can/ehb.dbc): the E2E checks of ehctl/can
/// (length, CRC, alive counter), then the signal checks (type 0..2, values in their
/// DBC ranges; type 2, deceleration, is unsupported here: this ECU has no vehicle
/// model). A frame failing any check is ignored. Only a frame passing all of them
/// refreshes the request timeout (50 ms), after which BrakeRequestFallback ramps the
/// request down (20 MPa/s) and then leaves the brake to the driver's pedal (pedal
/// source while the pedal is pressed, else the pressure chain holding zero).
/// Frames with other identifiers are ignored and counted. Sends EhbStatus every
/// 10 ms of sample time; its fault bits report what happened since the previous one.
#include <cstdint>
#include <vector>

#include "ehctl/can/brake_request_fallback.hpp"
#include "ehctl/can/e2e_receiver.hpp"
#include "ehctl_lcm/lcmt_ehb_can_frame.hpp"
#include "ehb_lcm.hpp"
#include "lcm_interface.hpp"
#include "sim/ehb_scenario.hpp"

namespace ehctl::bridge {

inline constexpr const char* kCanRxChannel = "EHCTL_CAN_RX";
inline constexpr const char* kCanTxChannel = "EHCTL_CAN_TX";
inline constexpr std::uint16_t kBrakeRequestDataId = 0x0101;
inline constexpr std::uint16_t kEhbStatusDataId = 0x0201;

/// What the endpoint has seen, for the summary.
struct CanCounts {
  std::int64_t frames = 0, used = 0, garbage = 0, unknown_id = 0, initial = 0;
  std::int64_t wrong_crc = 0, wrong_counter = 0, wrong_length = 0, out_of_range = 0;
  std::int64_t unsupported = 0, timeouts = 0, status_sent = 0;
};

class CanEndpoint {
 public:
  /// Subscribes to EHCTL_CAN_RX. `pedal_angle_span` [rad] scales the pedal travel.
  CanEndpoint(LcmInterface& lcm, double pedal_angle_span);
  CanEndpoint(const CanEndpoint&) = delete;
  CanEndpoint& operator=(const CanEndpoint&) = delete;

  /// Before the controller's step on sample `m`: the request in force replaces the
  /// scenario's (an external request while one is active, else the driver's pedal).
  void arbitrate(const EhbSensorsMessage& m, sim::EhbReference& ref);
  /// After the step: send EhbStatus when 10 ms of sample time have passed.
  void report(const EhbSensorsMessage& m, bool controller_fault);

  const CanCounts& counts() const { return counts_; }

 private:
  void on_frame(const ehctl_lcm::lcmt_ehb_can_frame& f);
  void on_brake_request(const ehctl_lcm::lcmt_ehb_can_frame& f);
  bool request_timed_out() const;
  /// Pedal position as a share of the pedal-angle sensor's span [%], 0..100.
  double pedal_travel_percent(const EhbSensorsMessage& m) const;

  /// Fault bits of EhbStatus, gathered between two status frames.
  enum Fault : std::uint8_t {
    kCrc = 1, kCounter = 2, kTimeout = 4, kLength = 8, kRange = 16, kUnsupported = 32,
    kController = 64, kUnknownId = 128,
  };

  LcmInterface& lcm_;
  double pedal_angle_span_;
  can::E2eReceiver receiver_;
  can::BrakeRequestFallback<double> fallback_;
  std::int64_t now_us_ = 0;            // utime of the latest sample: the ECU's clock
  std::int64_t last_request_us_ = 0;   // latest frame that passed every check
  bool heard_ = false, was_timed_out_ = false;
  std::int64_t next_status_us_ = 0, tx_seq_ = 0;
  std::uint8_t faults_ = 0, status_counter_ = 0;
  CanCounts counts_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace ehctl::bridge
