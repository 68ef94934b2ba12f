// CanEndpoint over memq:// on the ECU's own clock (sample utime): the arbitration it
// hands the controller, the reaction to a silent requester at exactly the documented
// times, and the EhbStatus frames it sends (decoded with the generated code, CRC
// checked with the library's E2E CRC).
#include <gtest/gtest.h>

#include <vector>

#include "can_endpoint.hpp"
#include "ehb.h"
#include "ehctl/can/e2e_receiver.hpp"
#include "pump.hpp"
#include "rt_util.hpp"

namespace ehctl::bridge {
namespace {

using ehctl_lcm::lcmt_ehb_can_frame;
using ehctl_lcm::lcmt_ehb_sensors;

using test::pump;

lcmt_ehb_can_frame request(std::uint8_t counter, double pressure_mpa, std::uint8_t type = 1) {
  ehb_brake_request_t r;
  ehb_brake_request_init(&r);
  r.brk_req_type = type;
  r.brk_req_requester = EHB_BRAKE_REQUEST_BRK_REQ_REQUESTER_AEB_CHOICE;
  r.brk_req_target_pressure = ehb_brake_request_brk_req_target_pressure_encode(pressure_mpa);
  lcmt_ehb_can_frame f{};
  f.arbitration_id = EHB_BRAKE_REQUEST_FRAME_ID;
  f.dlc = 8;
  auto* b = reinterpret_cast<std::uint8_t*>(f.data);
  ehb_brake_request_pack(b, &r, 8);
  can::e2e_protect(kBrakeRequestDataId, counter, b, 8);
  return f;
}

struct Rig {
  Lcm lcm{"memq://"};
  CanEndpoint can{lcm, 0.2};
  std::vector<ehb_ehb_status_t> status;
  std::vector<std::int64_t> status_us;
  std::vector<std::uint8_t> buf;
  std::int64_t now_us = 0;
  Rig() {
    lcm.subscribe(kCanTxChannel, [this](const void* d, int n) {
      lcmt_ehb_can_frame f;
      ASSERT_TRUE(decode_message(d, n, f));
      const auto* b = reinterpret_cast<const std::uint8_t*>(f.data);
      ASSERT_EQ(f.arbitration_id, int(EHB_EHB_STATUS_FRAME_ID));
      ASSERT_EQ(b[0], can::e2e_crc(kEhbStatusDataId, b, 8));
      ehb_ehb_status_t s;
      ASSERT_EQ(ehb_ehb_status_unpack(&s, b, 8), 0);
      status.push_back(s);
      status_us.push_back(f.utime);
    });
  }
  void send(const lcmt_ehb_can_frame& f) {
    publish_message(lcm, kCanRxChannel, f, buf);
    pump(lcm);
  }
  /// One 1 ms control step: arbitration, then the status report.
  sim::EhbReference step(double pressure_pa = 0) {
    lcmt_ehb_sensors m{};
    m.utime = now_us;
    m.master_pressure_pa = pressure_pa;
    sim::EhbReference ref;
    ref.pressure_request_pa = 123;  // the scenario's: must be replaced
    can.arbitrate(m, ref);
    can.report(m, false);
    pump(lcm);
    now_us += 1000;
    return ref;
  }
};

TEST(CanEndpoint, FollowsARequestAndRampsItDownWhenTheRequesterFallsSilent) {
  Rig r;
  std::uint8_t c = 0;
  // 10 ms frames at 8 MPa from t = 0; the first only synchronises
  for (int k = 0; k < 100; ++k) {
    if (k % 10 == 0) r.send(request(c++ % 15, 8.0));
    const auto ref = r.step(8e6);
    if (k >= 10) {
      EXPECT_FALSE(ref.pedal);
      EXPECT_DOUBLE_EQ(ref.pressure_request_pa, 8e6);
    }
  }
  EXPECT_EQ(r.can.counts().initial, 1);
  EXPECT_EQ(r.can.counts().used, 9);
  // A frame is stamped with the latest sample's utime: the last usable one, sent
  // before the 90 ms sample, at 89 ms. Silence from here: timed out once more than
  // 50 ms have passed, i.e. at the 140 ms sample, which starts the ramp from 8 MPa;
  // then 20 kPa per 1 ms step.
  while (r.now_us < 140000) EXPECT_DOUBLE_EQ(r.step().pressure_request_pa, 8e6);
  EXPECT_EQ(r.can.counts().timeouts, 0);
  EXPECT_DOUBLE_EQ(r.step().pressure_request_pa, 8e6);  // 140 ms: ramp starts
  EXPECT_EQ(r.can.counts().timeouts, 1);
  EXPECT_NEAR(r.step().pressure_request_pa, 8e6 - 20e3, 1e-3);
  // 8 MPa / 20 MPa/s = 400 ms after 140 ms: the request is gone at the 540 ms sample
  while (r.now_us < 539000) EXPECT_GT(r.step().pressure_request_pa, 0.0);
  EXPECT_NEAR(r.step().pressure_request_pa, 20e3, 1e-3);  // 539 ms
  const auto gone = r.step();  // 540 ms
  EXPECT_DOUBLE_EQ(gone.pressure_request_pa, 0.0);
  EXPECT_FALSE(gone.pedal);  // pedal released: the pressure chain holds zero
  // status frames every 10 ms, counters 0..14 wrapping, the modes in order
  ASSERT_GT(r.status.size(), 50u);
  for (std::size_t i = 1; i < r.status.size(); ++i) {
    EXPECT_EQ(r.status_us[i] - r.status_us[i - 1], 10000);
    EXPECT_EQ(r.status[i].ehb_st_alive_counter, (r.status[i - 1].ehb_st_alive_counter + 1) % 15);
  }
  const auto at = [&](std::int64_t us) {
    for (std::size_t i = 0; i < r.status.size(); ++i)
      if (r.status_us[i] == us) return r.status[i];
    ADD_FAILURE() << "no status at " << us;
    return r.status[0];
  };
  EXPECT_EQ(at(50000).ehb_st_mode, EHB_EHB_STATUS_EHB_ST_MODE_EXTERNAL_REQUEST_CHOICE);
  EXPECT_EQ(at(50000).ehb_st_measured_pressure, 8000);
  // each status frame goes out after that sample's arbitration
  EXPECT_EQ(at(130000).ehb_st_fault_timeout, 0);
  EXPECT_EQ(at(140000).ehb_st_mode, EHB_EHB_STATUS_EHB_ST_MODE_RAMP_DOWN_CHOICE);
  EXPECT_EQ(at(140000).ehb_st_fault_timeout, 1);
  EXPECT_EQ(at(530000).ehb_st_mode, EHB_EHB_STATUS_EHB_ST_MODE_RAMP_DOWN_CHOICE);
  EXPECT_EQ(at(540000).ehb_st_mode, EHB_EHB_STATUS_EHB_ST_MODE_DRIVER_PEDAL_CHOICE);
  EXPECT_EQ(at(540000).ehb_st_request_active, 0);
  EXPECT_EQ(at(540000).ehb_st_fault_timeout, 1);  // the requester is still silent
}

TEST(CanEndpoint, RejectedFramesSetTheirFaultBitOnceAndDoNotRefreshTheTimeout) {
  Rig r;
  r.send(request(0, 5.0));
  r.send(request(1, 5.0));
  r.step();  // status at 0 ms
  auto bad_crc = request(2, 5.0);
  bad_crc.data[0] ^= 0x01;
  r.send(bad_crc);
  auto short_frame = request(2, 5.0);
  short_frame.dlc = 7;
  r.send(short_frame);
  r.send(request(1, 5.0));         // repeated counter
  r.send(request(2, 30.0));        // 30 MPa: raw value beyond the DBC's 20 MPa
  r.send(request(3, 5.0, 2));      // deceleration: unsupported
  auto other = request(4, 5.0);
  other.arbitration_id = 0x555;
  r.send(other);
  for (int k = 0; k < 10; ++k) r.step();
  ASSERT_EQ(r.status.size(), 2u);
  const auto& s = r.status[1];
  EXPECT_EQ(s.ehb_st_fault_crc, 1);
  EXPECT_EQ(s.ehb_st_fault_dlc, 1);
  EXPECT_EQ(s.ehb_st_fault_counter, 1);
  EXPECT_EQ(s.ehb_st_fault_range, 1);
  EXPECT_EQ(s.ehb_st_fault_unsupported, 1);
  EXPECT_EQ(s.ehb_st_unknown_id_seen, 1);
  EXPECT_EQ(s.ehb_st_mode, EHB_EHB_STATUS_EHB_ST_MODE_EXTERNAL_REQUEST_CHOICE);
  for (int k = 0; k < 10; ++k) r.step();
  EXPECT_EQ(r.status[2].ehb_st_fault_crc, 0);  // reported once, for its period
  // the out-of-range and unsupported frames passed E2E but refreshed nothing: the
  // request (last used at 0 ms) times out after 50 ms
  while (r.now_us <= 50000) r.step();
  EXPECT_EQ(r.can.counts().timeouts, 0);
  r.step();
  EXPECT_EQ(r.can.counts().timeouts, 1);
}

}  // namespace
}  // namespace ehctl::bridge
