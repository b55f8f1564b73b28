// Fuzz driver: the DSL front end (parse + elaborate, no emit). The text is either accepted
// or rejected with dsl::Error at a position (line and column >= 1) and a printable
// diagnostic; any other exception escapes and counts as a crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dsl/frontend.hpp"
#include "fuzz_check.hpp"

namespace {

// The input stands for a file in models/, so an `include "vehicle.rti"` among the seeds
// reads the checkout's file, the same from any working directory.
const std::string kFile = std::string(RTIGEN_SOURCE_DIR) + "/models/fuzz_input.rti";

void check_located(const rtigen::dsl::Error& e) {
  using rtigen::fuzz::require;
  require(!e.loc.file.empty(), "a DSL error without a file: " + e.message);
  require(e.loc.line >= 1 && e.loc.col >= 1,
          "a DSL error without a line and column: " + e.loc.file + ": " + e.message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    rtigen::dsl::Program p = rtigen::dsl::parse_string(text, kFile);
    (void)p;
  } catch (const rtigen::dsl::Error& e) {
    check_located(e);
    for (const rtigen::dsl::Error& m : e.more) check_located(m);
    rtigen::fuzz::require(!rtigen::dsl::format_diagnostic(e).empty(), "an empty diagnostic");
  }
  return 0;
}
