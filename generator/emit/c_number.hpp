#pragma once
#include <string>

namespace rtigen::emit {
// A double as a C89 literal that reads back to the same bits, in its shortest form
// ("0.1", "2.0", "1e-05", "(-3.5)"); infinities as HUGE_VAL from <math.h>.
std::string c_number(double v);
}  // namespace rtigen::emit
