#pragma once
/// @file
/// CRC-8 with the SAE J1850 polynomial (0x1D, most significant bit first, not
/// reflected), bit by bit: a CAN payload is at most 8 bytes, so no table is needed.
///
/// Two ways of using it:
///   - crc8_sae_j1850(): the full SAE J1850 CRC, register preset 0xFF, result XORed
///     with 0xFF (AUTOSAR Crc_CalculateCRC8). Check value: "123456789" -> 0x4B.
///   - crc8_update() with a register preset of 0x00 and no final XOR: what AUTOSAR
///     E2E profile 1 ends up computing. Profile 1 chains Crc_CalculateCRC8 calls with
///     start value 0xFF (which the library XORs into 0x00) and XORs the final result
///     with 0xFF again, cancelling the library's XOR-out. The same parameters are
///     CRC-8/GSM-A, check value "123456789" -> 0x37.
#include <cstddef>
#include <cstdint>

namespace ehctl::can {

inline constexpr std::uint8_t kCrc8SaeJ1850Polynomial = 0x1D;

/// Feed `size` bytes into a CRC register `reg` (no preset, no final XOR).
constexpr std::uint8_t crc8_update(std::uint8_t reg, const std::uint8_t* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    reg = static_cast<std::uint8_t>(reg ^ data[i]);
    for (int bit = 0; bit < 8; ++bit) {
      reg = (reg & 0x80u) ? static_cast<std::uint8_t>((reg << 1) ^ kCrc8SaeJ1850Polynomial)
                          : static_cast<std::uint8_t>(reg << 1);
    }
  }
  return reg;
}

/// Feed one byte.
constexpr std::uint8_t crc8_update(std::uint8_t reg, std::uint8_t byte) {
  return crc8_update(reg, &byte, 1);
}

/// SAE J1850 CRC-8: preset 0xFF, final XOR 0xFF.
constexpr std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t size) {
  return static_cast<std::uint8_t>(crc8_update(0xFF, data, size) ^ 0xFF);
}

}  // namespace ehctl::can
