// Minimal Cortex-M4F start-up, shared by the size image (size_loop.cpp) and the emulator image
// (icount_main.cpp): vector table, FPU on, .data/.bss set-up, then firmware_main(), the image's own.
// A real board adds its clocks and interrupts; nothing here affects the estimator's size.

#include <cstdint>

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])(), (*__init_array_end[])();
void Reset_Handler();
void Default_Handler();
void firmware_main();
}

// No errno on this target (-fno-math-errno); what of libm still sets it (fmodf's wrapper) writes
// here rather than into newlib's reentrancy structure (100 B of .data).
extern "C" int* __errno() {
  static int error;
  return &error;
}

extern "C" void Default_Handler() {
  for (;;) {
  }
}

// Initial stack pointer, then reset, NMI, hard fault, and the other system exceptions.
__attribute__((section(".isr_vector"), used)) void (*const vector_table[16])() = {
    reinterpret_cast<void (*)()>(&_estack), Reset_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, nullptr, nullptr, nullptr, nullptr,
    Default_Handler, Default_Handler, nullptr, Default_Handler, Default_Handler};

extern "C" void Reset_Handler() {
  // CP10 and CP11 full access (CPACR), before the first floating-point instruction.
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u) |= 0xFu << 20;
  __asm volatile("dsb\n isb");
  for (std::uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  for (auto f = __init_array_start; f < __init_array_end; ++f) (*f)();
  firmware_main();
  for (;;) {
  }
}
