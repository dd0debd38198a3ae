/* tests/mcu/startup.c - reset code for QEMU's mps2 boards (scripts/mcu-check): the vector table,
 * the FPU switched on (the hard-float ABI needs it before the first floating-point instruction),
 * .data copied from flash, .bss zeroed, newlib's semihosting (rdimon) set up, then main. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

extern uint32_t __stack_top, __data_load, __data_start, __data_end, __bss_start__, __bss_end__;
extern void initialise_monitor_handles(void);
extern int main(void);

void Reset_Handler(void);
void Fault_Handler(void);

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&__stack_top, Reset_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler, Fault_Handler, Fault_Handler, 0, 0, 0, 0, Fault_Handler, Fault_Handler, 0,
    Fault_Handler, Fault_Handler};

void Reset_Handler(void) {
  volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
  uint32_t *src = &__data_load, *dst = &__data_start;
  *cpacr |= 0xFu << 20; /* CP10, CP11: full access */
  __asm volatile("dsb\n\tisb" ::: "memory");
  while (dst < &__data_end) *dst++ = *src++;
  for (dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0;
  initialise_monitor_handles();
  exit(main());
}

void Fault_Handler(void) {
  uint32_t ipsr;
  __asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  printf("mcu: fault, exception %lu\n", (unsigned long)ipsr);
  exit(3);
}

/* newlib's exit runs the fini arrays through _fini (crti/crtn are not linked: -nostartfiles). */
void _init(void);
void _fini(void);
void _init(void) {}
void _fini(void) {}
