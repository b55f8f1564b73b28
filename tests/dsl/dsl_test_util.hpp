#pragma once
// Helpers for the DSL tests: run the front end on text, check the error position and
// message, evaluate elaborated expressions numerically.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "dsl/frontend.hpp"

namespace rtigen::dsl::test {

// The error that parse_string(src) throws; fails the test if it throws nothing.
Error error_of(const std::string& src, const std::map<std::string, double>& overrides = {},
               const std::string& filename = "t.rti");

// Asserts that `src` fails at line:col with a message containing `phrase`.
#define EXPECT_DSL_ERROR(src, want_line, want_col, phrase)                                    \
  do {                                                                               \
    ::rtigen::dsl::Error e_ = ::rtigen::dsl::test::error_of(src);                    \
    EXPECT_EQ(e_.loc.line, (want_line)) << ::rtigen::dsl::format_diagnostic(e_);          \
    EXPECT_EQ(e_.loc.col, (want_col)) << ::rtigen::dsl::format_diagnostic(e_);            \
    EXPECT_NE(e_.message.find(phrase), std::string::npos)                            \
        << "message: " << e_.message;                                                \
  } while (0)

// The one model of `src` (file name t.rti); fails the test if there is not exactly one.
model::Model only_model(const std::string& src);

// A model around `body` (one statement a line), with state x declared first.
std::string model(const std::string& body);

// Values of `exprs` with variables set by name ("x" -> 1.5); unnamed variables are 0.
std::vector<double> eval(const model::Model& m, const std::vector<sym::Expr>& exprs,
                         const std::map<std::string, double>& vars);

// A fresh directory for files that include each other.
std::string temp_dir(const std::string& name);
void write_file(const std::string& path, const std::string& text);

}  // namespace rtigen::dsl::test
