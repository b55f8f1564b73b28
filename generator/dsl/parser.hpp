#pragma once
// Recursive-descent parser for .rti files. Every recursive path (parentheses, calls,
// unary minus, powers, vector literals, loops, includes) passes one depth counter
// shared across included files, so hostile nesting is an error, never a stack overflow.
#include <string>

#include "dsl/ast.hpp"
#include "dsl/source.hpp"

namespace rtigen::dsl {

// Parses `file` (already in `sources`) and every file it includes.
ast::File parse_source(SourceSet& sources, const SourceFile& file);

// Names that start statements or blocks; they cannot name anything.
bool is_keyword(const std::string& name);

}  // namespace rtigen::dsl
