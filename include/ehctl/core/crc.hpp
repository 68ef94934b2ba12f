#pragma once
/// @file
/// CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection, no final
/// XOR; its check value, the CRC of the ASCII bytes "123456789", is 0x29B1). Guards
/// the frames of a serial link (the ECU image's processor-in-the-loop UART) and names a
/// calibration. Bitwise, no table: 0.5 KB of flash saved on a microcontroller, and a
/// frame of ~30 bytes costs a few hundred cycles.

#include <cstddef>
#include <cstdint>

namespace ehctl {

/// CRC of `size` bytes at `data`, continuing from `crc` (0xFFFF to start).
constexpr std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t size,
                                    std::uint16_t crc = 0xFFFF) {
  for (std::size_t i = 0; i < size; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (static_cast<std::uint16_t>(data[i]) << 8));
    for (int bit = 0; bit < 8; ++bit)
      crc = (crc & 0x8000u) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021u)
                            : static_cast<std::uint16_t>(crc << 1);
  }
  return crc;
}

}  // namespace ehctl
