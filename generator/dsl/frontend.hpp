#pragma once
// The DSL front end: .rti text in, elaborated models out. This is the whole public
// interface of generator/dsl; everything else in the folder is its implementation.
//
//   try {
//     rtigen::dsl::Program p = rtigen::dsl::parse_file("models/chain.rti", {{"nm", 5}});
//   } catch (const rtigen::dsl::Error& e) {
//     std::cerr << rtigen::dsl::format_diagnostic(e);  // file:line:col: error: ...
//     return 2;
//   }
#include <map>
#include <string>
#include <vector>

#include "dsl/diagnostics.hpp"
#include "model/model.hpp"
#include "ocp/ocp.hpp"

namespace rtigen::dsl {

// Everything a file defines. OCP and MHE blocks join as new members in their issue.
// Not copyable: the problems point into `models` (moving keeps those addresses).
struct Program {
  Program() = default;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  Program(Program&&) = default;
  Program& operator=(Program&&) = default;
  std::vector<model::Model> models;  // in file order, names unique
  std::vector<ocp::Problem> problems;  // ocp (and mhe) blocks, in file order
  const model::Model* find_model(const std::string& name) const;
};

// `overrides` replace the values of named model-level consts (`rtigen m.rti -D nm=5`);
// an override that names no const is an error. Throws dsl::Error, with source_line
// filled in, for every problem with the input: the first error found, carrying the
// others of the same run in `more` (up to diag::kMaxErrors in all; format_diagnostic
// prints them all).
Program parse_file(const std::string& path, const std::map<std::string, double>& overrides = {});
// As parse_file, for text in memory; `filename` is used in diagnostics and includes
// are resolved relative to its directory.
Program parse_string(const std::string& text, const std::string& filename,
                     const std::map<std::string, double>& overrides = {});

// For command lines: parses "name=value" (value a decimal number) into `overrides`;
// throws dsl::Error (no position) if malformed or repeated.
void add_override(const std::string& assignment, std::map<std::string, double>& overrides);

}  // namespace rtigen::dsl
