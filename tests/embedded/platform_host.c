/* The harness's platform on the host: stdout and the exit status. */
#include <stdio.h>
#include <stdlib.h>
#include "platform.h"

void platform_init(void) {}

void platform_write(const char *s) { fputs(s, stdout); }

unsigned long platform_instructions(void) { return 0; }

void platform_exit(int code)
{
    fflush(stdout);
    exit(code);
}
