#pragma once
// Elaboration: from the syntax tree to rtigen::model::Model. Constants are folded,
// loops unrolled, vectors flattened to elements, user functions expanded inline and
// the smooth stand-ins written out as graph operations.
#include <map>
#include <string>
#include <vector>

#include "diagnostics/error_list.hpp"
#include "dsl/ast.hpp"
#include "model/model.hpp"

namespace rtigen::dsl {

// `overrides` replace the values of model-level scalar consts of that name (in every
// model that has one); an override that matches no const is an error. `file_name`
// locates the "no model" error. The errors of the statements go to `errors` (each
// statement after an error is still elaborated, so one run finds them all); the models
// are complete only if `errors` stays empty.
std::vector<model::Model> elaborate(const ast::File& file, const std::string& file_name,
                                    const std::map<std::string, double>& overrides,
                                    diag::ErrorList& errors);

}  // namespace rtigen::dsl
