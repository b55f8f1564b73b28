#pragma once
// A kernel's text (generator/kernels/) ready to paste into a generated unit: the
// prefix rti_/RTI_ replaced by the unit's, and its local #include "..." lines dropped
// (the unit provides what they declare, in the right order), but for those of .c
// files, the kernel's parts, which are replaced by the parts' text.
#include <string>
#include <string_view>

namespace rtigen::emit {
std::string kernel_text(std::string_view name, const std::string& prefix);
// The same for any text written with the rti_ prefix.
std::string with_prefix(std::string_view text, const std::string& prefix);
// A prefix in capitals, as the unit's macros take it.
std::string upper(std::string s);
}  // namespace rtigen::emit
