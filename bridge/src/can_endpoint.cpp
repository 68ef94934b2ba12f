#include "can_endpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "ehb.h"

namespace ehctl::bridge {
namespace {

constexpr std::int64_t kStatusPeriodUs = EHB_EHB_STATUS_CYCLE_TIME_MS * 1000;
constexpr double kDriverBrakingTravel = 2.0;  // [%] pedal travel above which the driver brakes

}  // namespace

CanEndpoint::CanEndpoint(LcmInterface& lcm, double pedal_angle_span)
    : lcm_(lcm),
      pedal_angle_span_(pedal_angle_span),
      receiver_(can::E2eConfig{kBrakeRequestDataId, EHB_BRAKE_REQUEST_LENGTH, 2, 50000}) {
  buffer_.resize(64);
  lcm_.subscribe(kCanRxChannel, [this](const void* data, int size) {
    ehctl_lcm::lcmt_ehb_can_frame f;
    ++counts_.frames;
    if (!decode_message(data, size, f) || f.dlc < 0 || f.dlc > 8) {
      ++counts_.garbage;
      return;
    }
    on_frame(f);
  });
}

void CanEndpoint::on_frame(const ehctl_lcm::lcmt_ehb_can_frame& f) {
  if (!f.is_extended_id && f.arbitration_id == int(EHB_BRAKE_REQUEST_FRAME_ID)) {
    on_brake_request(f);
  } else {
    ++counts_.unknown_id;  // includes our own EhbStatus if a bus echoes it
    faults_ |= kUnknownId;
  }
}

void CanEndpoint::on_brake_request(const ehctl_lcm::lcmt_ehb_can_frame& f) {
  using can::E2eStatus;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(f.data);
  switch (receiver_.check(bytes, std::uint8_t(f.dlc), now_us_)) {
    case E2eStatus::kOk:
    case E2eStatus::kOkSomeLost:
      break;
    case E2eStatus::kInitial:
      ++counts_.initial;
      return;
    case E2eStatus::kRepeated:
    case E2eStatus::kWrongSequence:
    case E2eStatus::kInvalidCounter:
      ++counts_.wrong_counter;
      faults_ |= kCounter;
      return;
    case E2eStatus::kWrongCrc:
      ++counts_.wrong_crc;
      faults_ |= kCrc;
      return;
    case E2eStatus::kWrongLength:
      ++counts_.wrong_length;
      faults_ |= kLength;
      return;
  }
  ehb_brake_request_t r;
  ehb_brake_request_unpack(&r, bytes, std::size_t(f.dlc));
  if (!ehb_brake_request_brk_req_type_is_in_range(r.brk_req_type) ||
      !ehb_brake_request_brk_req_requester_is_in_range(r.brk_req_requester) ||
      !ehb_brake_request_brk_req_target_pressure_is_in_range(r.brk_req_target_pressure) ||
      !ehb_brake_request_brk_req_target_decel_is_in_range(r.brk_req_target_decel)) {
    ++counts_.out_of_range;
    faults_ |= kRange;
    return;
  }
  if (r.brk_req_type == EHB_BRAKE_REQUEST_BRK_REQ_TYPE_DECELERATION_CHOICE) {
    ++counts_.unsupported;
    faults_ |= kUnsupported;
    return;
  }
  ++counts_.used;
  heard_ = true;
  last_request_us_ = now_us_;
  const double target_mpa =
      r.brk_req_type == EHB_BRAKE_REQUEST_BRK_REQ_TYPE_PRESSURE_CHOICE
          ? ehb_brake_request_brk_req_target_pressure_decode(r.brk_req_target_pressure)
          : 0.0;
  fallback_.request(target_mpa * 1e6);
}

double CanEndpoint::pedal_travel_percent(const EhbSensorsMessage& m) const {
  const double angle = std::isfinite(m.pedal_angle_rad) ? m.pedal_angle_rad : 0.0;
  return std::clamp(100.0 * angle / pedal_angle_span_, 0.0, 100.0);
}

bool CanEndpoint::request_timed_out() const {
  return !heard_ || now_us_ - last_request_us_ > receiver_.config().timeout_us;
}

void CanEndpoint::arbitrate(const EhbSensorsMessage& m, sim::EhbReference& ref) {
  now_us_ = m.utime;
  const bool timed_out = request_timed_out();
  if (heard_ && timed_out && !was_timed_out_) ++counts_.timeouts;
  was_timed_out_ = timed_out;
  if (heard_ && timed_out) faults_ |= kTimeout;
  const double request = fallback_.update(now_us_, timed_out);
  // No external request: the driver's pedal commands; with the pedal released the
  // pressure chain holds zero (as after a released request, so a release is not also a
  // switch of gains).
  ref.pedal = !fallback_.active() && pedal_travel_percent(m) > kDriverBrakingTravel;
  ref.pressure_request_pa = fallback_.active() ? request : 0.0;
}

void CanEndpoint::report(const EhbSensorsMessage& m, bool controller_fault) {
  if (controller_fault) faults_ |= kController;
  if (m.utime < next_status_us_) return;
  next_status_us_ = m.utime + kStatusPeriodUs;

  using Mode = can::BrakeRequestFallback<double>::Mode;
  const double travel = pedal_travel_percent(m);
  ehb_ehb_status_t s;
  ehb_ehb_status_init(&s);
  s.ehb_st_mode = controller_fault ? EHB_EHB_STATUS_EHB_ST_MODE_FAULT_CHOICE
                  : fallback_.mode() == Mode::kFollowing
                      ? EHB_EHB_STATUS_EHB_ST_MODE_EXTERNAL_REQUEST_CHOICE
                  : fallback_.mode() == Mode::kRampDown
                      ? EHB_EHB_STATUS_EHB_ST_MODE_RAMP_DOWN_CHOICE
                      : EHB_EHB_STATUS_EHB_ST_MODE_DRIVER_PEDAL_CHOICE;
  const double pressure_mpa = std::isfinite(m.master_pressure_pa) ? m.master_pressure_pa * 1e-6 : 0.0;
  s.ehb_st_measured_pressure =
      ehb_ehb_status_ehb_st_measured_pressure_encode(std::clamp(pressure_mpa, 0.0, 25.0));
  s.ehb_st_pedal_travel = ehb_ehb_status_ehb_st_pedal_travel_encode(travel);
  s.ehb_st_fault_crc = (faults_ & kCrc) != 0;
  s.ehb_st_fault_counter = (faults_ & kCounter) != 0;
  s.ehb_st_fault_timeout = (faults_ & kTimeout) != 0;
  s.ehb_st_fault_dlc = (faults_ & kLength) != 0;
  s.ehb_st_fault_range = (faults_ & kRange) != 0;
  s.ehb_st_fault_unsupported = (faults_ & kUnsupported) != 0;
  s.ehb_st_fault_controller = (faults_ & kController) != 0;
  s.ehb_st_unknown_id_seen = (faults_ & kUnknownId) != 0;
  s.ehb_st_driver_braking = travel > kDriverBrakingTravel;
  s.ehb_st_request_active = fallback_.active();
  faults_ = 0;

  ehctl_lcm::lcmt_ehb_can_frame f{};
  f.utime = m.utime;
  f.seq = tx_seq_++;
  f.arbitration_id = int(EHB_EHB_STATUS_FRAME_ID);
  f.is_extended_id = false;
  f.dlc = EHB_EHB_STATUS_LENGTH;
  auto* bytes = reinterpret_cast<std::uint8_t*>(f.data);
  ehb_ehb_status_pack(bytes, &s, sizeof f.data);
  can::e2e_protect(kEhbStatusDataId, status_counter_, bytes, EHB_EHB_STATUS_LENGTH);
  status_counter_ = std::uint8_t((status_counter_ + 1) % can::kE2eCounterModulo);
  publish_message(lcm_, kCanTxChannel, f, buffer_);
  ++counts_.status_sent;
}

}  // namespace ehctl::bridge
