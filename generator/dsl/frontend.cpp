// parse_file / parse_string: load, parse, elaborate, and give every error its source
// line on the way out (one diagnostic path for all stages).
#include "dsl/frontend.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "dsl/elaborate.hpp"
#include "dsl/ocp_elaborate.hpp"
#include "dsl/parser.hpp"
#include "dsl/source.hpp"

namespace rtigen::dsl {
namespace {

// Thrown between stages when the list of errors is not empty.
struct Stop {};

template <class Load>
Program run(Load load, const std::string& name, const std::map<std::string, double>& overrides) {
  SourceSet sources;
  diag::ErrorList errors;
  // Each stage reports every error it finds; the next stage runs only on a clean
  // result (a broken tree or model would give errors that are consequences).
  auto check = [&] {
    if (!errors.empty()) throw Stop{};
  };
  try {
    const SourceFile& f = load(sources);
    ast::File file = parse_source(sources, f, errors);
    check();
    Program p;
    p.models = elaborate(file, name, overrides, errors);
    check();
    p.problems = elaborate_problems(file, p.models, errors);
    check();
    return p;
  } catch (const Stop&) {
  } catch (const diag::TooManyErrors&) {
  } catch (Error& e) {
    if (errors.empty()) {
      sources.attach_line(e);
      throw;
    }
    try {
      errors.add(std::move(e));
    } catch (const diag::TooManyErrors&) {
    }
  }
  Error e = errors.combined();
  sources.attach_line(e);
  for (Error& m : e.more) sources.attach_line(m);
  throw e;
}

}  // namespace

const model::Model* Program::find_model(const std::string& name) const {
  for (const model::Model& m : models)
    if (m.name == name) return &m;
  return nullptr;
}

Program parse_file(const std::string& path, const std::map<std::string, double>& overrides) {
  return run([&](SourceSet& s) -> const SourceFile& { return s.load(path, SourceLoc{}); }, path,
             overrides);
}

Program parse_string(const std::string& text, const std::string& filename,
                     const std::map<std::string, double>& overrides) {
  return run([&](SourceSet& s) -> const SourceFile& { return s.add(filename, text); }, filename,
             overrides);
}

void add_override(const std::string& a, std::map<std::string, double>& overrides) {
  const SourceLoc cl{"<command line>", 0, 0};
  std::size_t eq = a.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(cl, "override '" + a + "' must have the form name=value");
  std::string name = a.substr(0, eq), val = a.substr(eq + 1);
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(val.c_str(), &end);
  if (val.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw Error(cl, "override '" + a + "': '" + val + "' is not a finite number");
  if (!overrides.emplace(name, v).second)
    throw Error(cl, "override '" + name + "' is given twice");
}

}  // namespace rtigen::dsl
