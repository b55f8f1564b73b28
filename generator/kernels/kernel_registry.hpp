#pragma once
// The C kernels of generator/kernels/, embedded at build time (cmake/EmbedKernels.cmake).
#include <string_view>

namespace rtigen::kernels {
// Text of the kernel file `name` (e.g. "qp_dense.c"), as written with the rti_ prefix.
// Throws std::runtime_error for an unknown name.
std::string_view source(std::string_view name);
}  // namespace rtigen::kernels
