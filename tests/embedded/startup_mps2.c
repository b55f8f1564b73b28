/* Reset and fault handling of the bare-metal harness images for QEMU's MPS2 boards:
 * the vector table (initial stack pointer and handlers), .data copied from its load
 * address and .bss cleared (mps2.ld), the FPU enabled, then main. A fault reports
 * itself over semihosting and exits with a failure. */
#include "platform.h"

extern unsigned long _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);

#define CPACR (*(volatile unsigned long *)0xE000ED88UL)

void Reset_Handler(void)
{
    unsigned long *src = &_sidata, *dst;
    for (dst = &_sdata; dst < &_edata;) {
        *dst++ = *src++;
    }
    for (dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0;
    }
    CPACR |= 0xFUL << 20; /* CP10, CP11: full access to the FPU */
    __asm__ __volatile__("dsb\n\tisb" ::: "memory");
    platform_exit(main());
}

static void Fault_Handler(void)
{
    platform_write("harness: processor fault\n");
    platform_exit(2);
}

__attribute__((section(".isr_vector"), used))
static void (*const vectors[16])(void) = {
    (void (*)(void))&_estack, Reset_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler, Fault_Handler, 0, 0, 0, 0, Fault_Handler, Fault_Handler, 0,
    Fault_Handler, Fault_Handler};
