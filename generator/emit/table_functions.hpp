#pragma once
// The C of a data table (sym::PiecewisePoly): its breakpoints and coefficients as static
// const arrays and a static lookup function <prefix>_table_<name>(v), binary search
// with an iteration cap and Horner's rule, guarded by #ifndef <PREFIX>_TABLE_<NAME> so a
// unit whose functions share a prefix defines it once. c_function.cpp puts it in front
// of the first function that uses the table.
#include <string>

#include "symbolic/table.hpp"

namespace rtigen::emit {

std::string table_function_name(const std::string& prefix, const sym::PiecewisePoly& t);
std::string table_definition(const std::string& prefix, const std::string& real,
                             const sym::PiecewisePoly& t);

}  // namespace rtigen::emit
