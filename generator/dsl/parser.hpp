#pragma once
// Recursive-descent parser for .rti files. Every recursive path (parentheses, calls,
// unary minus, powers, vector literals, loops, includes) passes one depth counter
// shared across included files, so hostile nesting is an error, never a stack overflow.
#include <string>

#include "diagnostics/error_list.hpp"
#include "dsl/ast.hpp"
#include "dsl/source.hpp"

namespace rtigen::dsl {

// Parses `file` (already in `sources`) and every file it includes. Errors go to
// `errors`: after one, the parser skips to the end of the statement's line and goes
// on, so one run finds every syntax error (at most one per line); the tree is complete
// only if `errors` stays empty.
ast::File parse_source(SourceSet& sources, const SourceFile& file, diag::ErrorList& errors);

// Names that start statements or blocks; they cannot name anything.
bool is_keyword(const std::string& name);

}  // namespace rtigen::dsl
