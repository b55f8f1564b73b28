/* The harness's platform on QEMU's MPS2 boards (AN500 Cortex-M7, AN386 Cortex-M4):
 * ARM semihosting for output and exit (no newlib stdio, which would allocate its
 * buffers with malloc), and the CMSDK APB timer 0 as the clock. QEMU clocks the timer
 * at the boards' 25 MHz on virtual time; run with -icount shift=0 virtual time advances
 * 1 ns per instruction, so one tick is 40 instructions. */
#include "platform.h"

#define SYS_WRITE0 0x04
#define SYS_EXIT 0x18
#define ADP_STOPPED_APPLICATION_EXIT 0x20026
#define ADP_STOPPED_RUNTIME_ERROR 0x20023

#define TIMER0_CTRL (*(volatile unsigned long *)0x40000000UL)
#define TIMER0_VALUE (*(volatile unsigned long *)0x40000004UL)
#define TIMER0_RELOAD (*(volatile unsigned long *)0x40000008UL)
#define INSTRUCTIONS_PER_TICK 40UL /* 1 ns per instruction, 25 MHz */

static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ __volatile__("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void platform_init(void)
{
    TIMER0_CTRL = 0;
    TIMER0_RELOAD = 0xffffffffUL;
    TIMER0_VALUE = 0xffffffffUL;
    TIMER0_CTRL = 1; /* enable, counting down from the reload value */
}

void platform_write(const char *s) { semihost(SYS_WRITE0, s); }

unsigned long platform_instructions(void)
{
    return (0xffffffffUL - TIMER0_VALUE) * INSTRUCTIONS_PER_TICK;
}

void platform_exit(int code)
{
    semihost(SYS_EXIT, (const void *)(code == 0 ? ADP_STOPPED_APPLICATION_EXIT
                                                : ADP_STOPPED_RUNTIME_ERROR));
    for (;;) {
    }
}
