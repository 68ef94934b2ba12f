#pragma once
// What the control loop needs from the board: a serial port, a 1 kHz tick and a
// counter to time the controller step. ECU boards differ only here; board_mps2_an386.cpp
// is QEMU's MPS2 AN386 (CMSDK UART0, the Cortex-M4's SysTick at 25 MHz).
#include <cstddef>
#include <cstdint>

namespace board {

/// Clocks, the UART and SysTick (1 kHz, interrupt counting ticks()).
void init();

/// A received byte, if one is waiting (never blocks).
bool uart_read(std::uint8_t& byte);
/// Sends `n` bytes (blocks while the transmitter is full).
void uart_write(const std::uint8_t* data, std::size_t n);

/// 1 ms ticks since init() (the SysTick interrupt).
std::uint32_t ticks();
/// Sleeps until a byte has arrived (or the next tick): returns at once if one waits.
void wait_for_byte();

/// SysTick's current value; it counts down at the core clock and reloads every 1 ms.
std::uint32_t counter();
/// Counts between two counter() readings less than 1 ms apart.
std::uint32_t counts_between(std::uint32_t start, std::uint32_t end);

/// Stack bytes ever used since reset (the unpainted part; startup paints it).
std::uint16_t stack_used();

}  // namespace board
