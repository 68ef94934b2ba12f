// CRC-8 SAE J1850 against published check values, and the E2E profile 1 CRC against
// values computed by GF(2) long division of the message polynomial (independent of the
// shift-register code under test).
#include "ehctl/can/crc8.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <vector>

#include "ehctl/can/e2e_receiver.hpp"

namespace ehctl::can {
namespace {

std::uint8_t j1850(const std::vector<std::uint8_t>& b) { return crc8_sae_j1850(b.data(), b.size()); }

TEST(Crc8, SaeJ1850CheckValue) {
  const char* check = "123456789";  // the catalogue's check input
  EXPECT_EQ(crc8_sae_j1850(reinterpret_cast<const std::uint8_t*>(check), std::strlen(check)),
            0x4B);
}

TEST(Crc8, AutosarCrcLibraryTable) {
  // The SAE J1850 test vectors of the AUTOSAR CRC library specification.
  EXPECT_EQ(j1850({0x00, 0x00, 0x00, 0x00}), 0x59);
  EXPECT_EQ(j1850({0xF2, 0x01, 0x83}), 0x37);
  EXPECT_EQ(j1850({0x0F, 0xAA, 0x00, 0x55}), 0x79);
  EXPECT_EQ(j1850({0x00, 0xFF, 0x55, 0x11}), 0xB8);
  EXPECT_EQ(j1850({0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}), 0xCB);
  EXPECT_EQ(j1850({0x92, 0x6B, 0x55}), 0x8C);
  EXPECT_EQ(j1850({0xFF, 0xFF, 0xFF, 0xFF}), 0x74);
}

TEST(Crc8, ZeroPresetNoXorIsGsmA) {
  // Preset 0x00 and no final XOR (what E2E profile 1 computes): CRC-8/GSM-A, check 0x37.
  const char* check = "123456789";
  EXPECT_EQ(crc8_update(0x00, reinterpret_cast<const std::uint8_t*>(check), 9), 0x37);
}

TEST(Crc8, ChainingEqualsOneCall) {
  const std::uint8_t b[] = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
  EXPECT_EQ(crc8_update(crc8_update(0xFF, b, 4), b + 4, 5), crc8_update(0xFF, b, 9));
}

TEST(E2eCrc, BrakeRequestFrames) {
  // BrakeRequest (data ID 0x0101), type Pressure, requester AEB, 5 MPa (raw 5000 =
  // 0x1388): byte 1 = 0x90 | counter. CRC over 01 01 <bytes 1..7>, by long division.
  std::array<std::uint8_t, 8> f{0, 0x91, 0x88, 0x13, 0, 0, 0, 0};
  EXPECT_EQ(e2e_crc(0x0101, f.data(), 8), 0x85);
  f[1] = 0x9E;  // counter 14
  EXPECT_EQ(e2e_crc(0x0101, f.data(), 8), 0xD9);
  e2e_protect(0x0101, 0, f.data(), 8);
  EXPECT_EQ(f[1], 0x90);
  EXPECT_EQ(f[0], 0xD8);
  // the CRC byte's own value does not enter the CRC
  f[0] = 0x00;
  EXPECT_EQ(e2e_crc(0x0101, f.data(), 8), 0xD8);
}

}  // namespace
}  // namespace ehctl::can
