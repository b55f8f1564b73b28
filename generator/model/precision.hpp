#pragma once
// The real type of generated code: `rtigen --precision` and the DSL's `precision`
// statement choose it per model and per solver; emit/c_number.hpp prints the dialect.
#include <optional>
#include <string_view>

namespace rtigen::model {

enum class Precision { Double, Single };

inline std::optional<Precision> parse_precision(std::string_view s) {
  if (s == "double") return Precision::Double;
  if (s == "single") return Precision::Single;
  return std::nullopt;
}

inline const char* precision_name(Precision p) { return p == Precision::Single ? "single" : "double"; }

}  // namespace rtigen::model
