// Fuzz driver: rtigen-qp without its file I/O: the Maros-Meszaros reader, then (for a
// problem small enough to solve quickly) the dense solver and the JSON report. A bad file
// is rejected with ParseError at "fuzz.qp:LINE" (or "fuzz.qp" when no line applies);
// a readable one is solved to a known status and printed as JSON that parses back.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "fuzz_check.hpp"
#include "mm_reader.hpp"
#include "qp_driver.hpp"
#include "qp_report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using rtigen::fuzz::require;
  const std::string text(reinterpret_cast<const char*>(data), size);
  rtigen::qp::MarosMeszarosProblem p;
  try {
    p = rtigen::qp::parse_maros_meszaros(text, "fuzz.qp");
  } catch (const rtigen::qp::ParseError& e) {
    const std::string what = e.what();
    require(rtigen::fuzz::starts_with(what, "fuzz.qp"), "a QP error that names no file: " + what);
    require(e.line() >= 0, "a negative line: " + what);
    return 0;
  }
  require(p.n >= 1 && p.m >= 0, "sizes accepted out of range");
  require(p.P.size() == static_cast<std::size_t>(p.n) * p.n && p.q.size() == static_cast<std::size_t>(p.n) &&
              p.A.size() == static_cast<std::size_t>(p.m) * p.n && p.l.size() == static_cast<std::size_t>(p.m) &&
              p.u.size() == static_cast<std::size_t>(p.m) && p.lb.size() == static_cast<std::size_t>(p.n) &&
              p.ub.size() == static_cast<std::size_t>(p.n),
          "blocks of the wrong size accepted");
  if (p.n > 40 || p.m > 40) return 0;  // the solver's cost, not the reader's
  rtigen::qp::DenseSolveResult r = rtigen::qp::solve_dense(p);
  require(std::string(rtigen::qp::status_name(r.status)) != "unknown",
          "an unknown solver status " + std::to_string(r.status));
  const std::string out = rtigen::qp::result_json(p, r);
  try {
    nlohmann::json j = nlohmann::json::parse(out);
    require(j.at("x").size() == r.x.size(), "the JSON's x has the wrong size");
  } catch (const nlohmann::json::exception& e) {
    rtigen::fuzz::broken(std::string("rtigen-qp printed invalid JSON: ") + e.what());
  }
  return 0;
}
