#pragma once
// What a fuzz driver asserts beyond "no crash": a broken promise of a reader is reported
// like a crash (abort), so libFuzzer keeps the input and the replay test fails on it.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace rtigen::fuzz {

[[noreturn]] inline void broken(const std::string& what) {
  std::fprintf(stderr, "fuzz: broken promise: %s\n", what.c_str());
  std::abort();
}

inline void require(bool ok, const std::string& what) {
  if (!ok) broken(what);
}

inline bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace rtigen::fuzz
