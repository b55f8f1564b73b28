#pragma once
// rtigen-qp's output: one JSON object per solved file. The text is always valid JSON,
// whatever bytes the file's `name` holds (the reader takes the name as bytes; invalid
// UTF-8 is replaced by U+FFFD on output) and whatever the solver returns (non-finite
// numbers become null).
#include <string>

#include "mm_reader.hpp"
#include "qp_driver.hpp"

namespace rtigen::qp {

std::string result_json(const MarosMeszarosProblem& p, const DenseSolveResult& r);

}  // namespace rtigen::qp
