/* What a closed-loop harness needs from where it runs: text output, a clock that
 * counts instructions, and an exit status. platform_mps2.c implements it for the
 * QEMU MPS2 boards (semihosting, a CMSDK timer on -icount time), platform_host.c with
 * stdio on the host build of the same harness. */
#ifndef HARNESS_PLATFORM_H
#define HARNESS_PLATFORM_H

void platform_init(void);
void platform_write(const char *s);
/* Instructions executed so far (0 on the host: its counts come from callgrind). */
unsigned long platform_instructions(void);
void platform_exit(int code);

#endif
