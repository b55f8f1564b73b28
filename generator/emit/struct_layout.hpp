#pragma once
// The memory layout of a struct that generated C text declares, as a C compiler lays it
// out: the generator states sizeof of each solver's struct (<PREFIX>_MEMORY_BYTES, the
// report's footprint) without a compiler. It reads the text through a small C
// preprocessor (#define with arguments, #if/#ifdef/#elif/#else/#endif, integer
// expressions with sizeof) and the typedefs of enums, structs and scalars; members are
// placed at their natural alignment (scalars aligned to their size, as on x86-64 and
// the ARM EABI).
#include <string>
#include <string_view>
#include <vector>

namespace rtigen::emit {

struct Abi {
  int pointer_bytes = 8;  // 8: LP64 hosts, 4: ILP32 (Cortex-M); long is as wide
};

struct MemberSize {
  std::string name;
  long bytes = 0;  // sizeof the member (arrays whole), padding not included
};

struct StructLayout {
  long bytes = 0;                   // sizeof the struct, padding included
  std::vector<MemberSize> members;  // in declaration order
};

// Layout of the struct type `type_name` (a typedef name) declared by `text`, with the
// macros `defines` defined (as by -D NAME). Throws std::runtime_error for what it does
// not understand (an unknown type, a non-constant array size, an unknown struct).
StructLayout struct_layout(std::string_view text, const std::string& type_name, const Abi& abi,
                           const std::vector<std::string>& defines = {});

}  // namespace rtigen::emit
