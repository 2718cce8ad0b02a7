/* Start-up for the MPS2 images (AN500: Cortex-M7, AN386: Cortex-M4F) under QEMU: the vector
 * table, the FPU enabled before any floating-point code, newlib's crt0 (rdimon: semihosting
 * for output and exit), and the libcall GCC emits for 64-bit atomics, which ARMv7-M lacks. */
#include <stdint.h>
#include <unistd.h>

extern void _start(void);        /* newlib's crt0: .bss, constructors, main, exit */
extern uint32_t __stack_top;     /* mps2.ld */
void ftalloc_reset_handler(void);

void ftalloc_reset_handler(void) {
  *(volatile uint32_t*)0xE000ED88u |= 0xFu << 20; /* CPACR: CP10, CP11 full access */
  __asm volatile("dsb\n isb");
  _start();
}

/* A fault ends the run with a failure, through semihosting, instead of hanging QEMU. */
static void fault(void) { _exit(99); }

/* Initial stack pointer, reset, NMI, HardFault, MemManage, BusFault, UsageFault, 4 reserved,
 * SVCall, DebugMonitor, reserved, PendSV, SysTick. */
__attribute__((section(".vectors"), used)) const uintptr_t vectors[16] = {
    (uintptr_t)&__stack_top, (uintptr_t)ftalloc_reset_handler, (uintptr_t)fault, (uintptr_t)fault,
    (uintptr_t)fault,        (uintptr_t)fault,                 (uintptr_t)fault, 0, 0, 0, 0,
    (uintptr_t)fault,        (uintptr_t)fault,                 0,                (uintptr_t)fault, (uintptr_t)fault};

/* std::atomic<uint64_t>::fetch_add (EffectiveProblemBuilder's process-wide ids): interrupts
 * masked around the update, the single core's only concurrency. */
uint64_t __atomic_fetch_add_8(volatile void* object, uint64_t value, int order) {
  (void)order;
  uint32_t primask;
  __asm volatile("mrs %0, primask\n cpsid i" : "=r"(primask));
  volatile uint64_t* counter = (volatile uint64_t*)object;
  const uint64_t old = *counter;
  *counter = old + value;
  __asm volatile("msr primask, %0" ::"r"(primask));
  return old;
}
