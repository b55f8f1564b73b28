#pragma once
// The front end reports through the shared diagnostics layer (generator/diagnostics/);
// these using-declarations let its code and its callers write dsl::Error and
// dsl::SourceLoc for the same types.
#include "diagnostics/error.hpp"
#include "diagnostics/source_location.hpp"

namespace rtigen::dsl {
using diag::Error;
using diag::format_diagnostic;
using diag::SourceLoc;
using diag::to_string;
}  // namespace rtigen::dsl
