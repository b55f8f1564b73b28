#include "dsl_test_util.hpp"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "symbolic/interpreter.hpp"

namespace rtigen::dsl::test {

Error error_of(const std::string& src, const std::map<std::string, double>& overrides,
               const std::string& filename) {
  try {
    parse_string(src, filename, overrides);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << src;
  return Error({}, "(no error)");
}

std::string model(const std::string& body) { return "model m\n  state x\n" + body + "end\n"; }

std::vector<double> eval(const model::Model& m, const std::vector<sym::Expr>& exprs,
                         const std::map<std::string, double>& vars) {
  const sym::Graph& g = *m.graph;
  std::vector<double> values(g.num_variables(), 0.0);
  for (std::size_t i = 0; i < g.num_variables(); ++i) {
    auto it = vars.find(g.variable_name(static_cast<int>(i)));
    if (it != vars.end()) values[i] = it->second;
  }
  return sym::evaluate<double>(g, exprs, values);
}

model::Model only_model(const std::string& src) {
  Program p = parse_string(src, "t.rti");
  EXPECT_EQ(p.models.size(), 1u);
  return std::move(p.models.at(0));
}

std::string temp_dir(const std::string& name) {
  namespace fs = std::filesystem;
  fs::path p = fs::temp_directory_path() / ("rtigen_dsl_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace rtigen::dsl::test
