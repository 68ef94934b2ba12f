// QEMU's mps2-an386 (ARM MPS2 + AN386, Cortex-M4F): chosen over netduinoplus2
// (STM32F405) because its UART is the simple CMSDK APB UART (four registers, no clock
// tree to set up) and QEMU's SysTick on it runs from the 25 MHz system clock, which
// under `-icount shift=0` turns SysTick counts into instruction counts (1 per 40).
#include "board.hpp"

namespace board {
namespace {

struct CmsdkUart {
  volatile std::uint32_t data;      // 0x00
  volatile std::uint32_t state;     // 0x04: bit 0 TX full, bit 1 RX full
  volatile std::uint32_t ctrl;      // 0x08: bit 0 TX enable, bit 1 RX enable
  volatile std::uint32_t intstatus; // 0x0C
  volatile std::uint32_t bauddiv;   // 0x10
};
struct SysTickRegs {
  volatile std::uint32_t ctrl;   // 0xE000E010: bit 0 enable, 1 interrupt, 2 core clock
  volatile std::uint32_t load;   // reload value
  volatile std::uint32_t val;    // current value (counts down)
  volatile std::uint32_t calib;
};

CmsdkUart& uart0() { return *reinterpret_cast<CmsdkUart*>(0x40004000u); }
SysTickRegs& systick() { return *reinterpret_cast<SysTickRegs*>(0xE000E010u); }

constexpr std::uint32_t kCoreClockHz = 25000000;  // MPS2 SYSCLK
constexpr std::uint32_t kTickHz = 1000;
constexpr std::uint32_t kReload = kCoreClockHz / kTickHz - 1;

volatile std::uint32_t g_ticks = 0;

}  // namespace

static volatile std::uint32_t& nvic_iser0() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000E100u); }
constexpr std::uint32_t kUart0RxIrq = 0;  // AN386: UARTRX0 is external interrupt 0

void init() {
  uart0().bauddiv = kCoreClockHz / 115200;
  // TX and RX enabled, RX interrupt on: it only wakes wait_for_interrupt(), the loop
  // reads the data register itself.
  uart0().ctrl = 0x3 | 0x8;
  nvic_iser0() = 1u << kUart0RxIrq;
  systick().load = kReload;
  systick().val = 0;
  systick().ctrl = 0x7;  // core clock, interrupt, enable
}

bool uart_read(std::uint8_t& byte) {
  if (!(uart0().state & 0x2u)) return false;
  byte = static_cast<std::uint8_t>(uart0().data);
  return true;
}

void uart_write(const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    while (uart0().state & 0x1u) {
    }
    uart0().data = data[i];
  }
}

std::uint32_t ticks() { return g_ticks; }
void wait_for_byte() {
  // Interrupts masked between the check and WFI: a byte arriving in between leaves its
  // interrupt pending, and a pending interrupt ends WFI even while masked.
  __asm volatile("cpsid i" ::: "memory");
  if (!(uart0().state & 0x2u)) __asm volatile("wfi" ::: "memory");
  __asm volatile("cpsie i" ::: "memory");
}

std::uint32_t counter() { return systick().val; }
std::uint32_t counts_between(std::uint32_t start, std::uint32_t end) {
  return start >= end ? start - end : start + (kReload + 1) - end;
}

}  // namespace board

extern "C" void SysTick_Handler() { board::g_ticks = board::g_ticks + 1; }
extern "C" void Uart0Rx_Handler() { board::uart0().intstatus = 0x2; }  // clear RX interrupt
