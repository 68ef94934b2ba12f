#include "ehctl/core/crc.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace {

TEST(Crc16Ccitt, CatalogueCheckValue) {
  // CRC-16/CCITT-FALSE's published check value: the CRC of the nine ASCII digits.
  const char* digits = "123456789";
  EXPECT_EQ(ehctl::crc16_ccitt(reinterpret_cast<const std::uint8_t*>(digits), 9), 0x29B1);
}

TEST(Crc16Ccitt, OneZeroByteByHand) {
  // 0xFFFF ^ 0x0000 shifted eight times, XOR 0x1021 while the top bit is set:
  // EFDF, CF9F, 8F1F, 0E1F, then four plain shifts 1C3E, 387C, 70F8, E1F0.
  const std::uint8_t zero = 0;
  EXPECT_EQ(ehctl::crc16_ccitt(&zero, 1), 0xE1F0);
}

TEST(Crc16Ccitt, ContinuesAcrossChunks) {
  const char* digits = "123456789";
  const auto* d = reinterpret_cast<const std::uint8_t*>(digits);
  EXPECT_EQ(ehctl::crc16_ccitt(d + 4, 5, ehctl::crc16_ccitt(d, 4)), 0x29B1);
}

TEST(Crc16Ccitt, EmptyInputIsTheInitialValue) {
  EXPECT_EQ(ehctl::crc16_ccitt(nullptr, 0), 0xFFFF);
}

}  // namespace
