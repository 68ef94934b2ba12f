// Reset and the vector table of a Cortex-M4F image: FPU on, .data copied from flash,
// .bss zeroed, the stack painted (for board::stack_used()), C++ constructors run, then
// main(). No C library start-up code (-nostartfiles), no heap, no exit.
#include <cstdint>

#include "board.hpp"

extern "C" {
extern std::uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern std::uint32_t __stack_bottom[], __stack_top[];
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void Reset_Handler();
void SysTick_Handler();
void Uart0Rx_Handler();
}

namespace {

constexpr std::uint32_t kStackPaint = 0x57AC57ACu;

[[noreturn]] void halt() {
  for (;;) __asm volatile("bkpt #0");
}

extern "C" void Default_Handler() { halt(); }

using Handler = void (*)();

// Cortex-M vector table: initial SP, 15 system exceptions, then the external
// interrupts the image uses (AN386: UART0 RX is IRQ 0).
struct VectorTable {
  std::uint32_t* initial_sp;
  Handler system[15];
  Handler irq[2];
};

__attribute__((section(".vectors"), used)) const VectorTable kVectors = {
    __stack_top,
    {Reset_Handler, Default_Handler /*NMI*/, Default_Handler /*HardFault*/,
     Default_Handler /*MemManage*/, Default_Handler /*BusFault*/, Default_Handler /*UsageFault*/,
     nullptr, nullptr, nullptr, nullptr, Default_Handler /*SVC*/, Default_Handler /*DebugMon*/,
     nullptr, Default_Handler /*PendSV*/, SysTick_Handler},
    {Uart0Rx_Handler, Default_Handler /*UART0 TX*/}};

}  // namespace

extern "C" __attribute__((noreturn)) void Reset_Handler() {
  // CP10 and CP11 full access: the FPU, before any float instruction runs.
  auto& cpacr = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  cpacr = cpacr | (0xFu << 20);
  __asm volatile("dsb\n isb" ::: "memory");

  for (std::uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* p = __bss_start; p < __bss_end;) *p++ = 0;
  // Paint the stack below the current frame.
  std::uint32_t* sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = __stack_bottom; p < sp - 16;) *p++ = kStackPaint;

  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  main();
  halt();
}

std::uint16_t board::stack_used() {
  const std::uint32_t* p = __stack_bottom;
  while (p < __stack_top && *p == kStackPaint) ++p;
  return static_cast<std::uint16_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(p));
}
