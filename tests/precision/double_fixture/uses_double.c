/* A unit that is clean C89 with every float warning on, yet computes in double: the
 * explicit casts hide it from the compiler, not from nm (check_single.sh must fail). */
#include <math.h>
float uses_double(float x, float y);
float uses_double(float x, float y) { return (float)((double)x * (double)y * 0.1) + (float)sin((double)x); }
