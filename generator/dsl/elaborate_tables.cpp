// Elaboration of data tables (`table kappa(s) = cubic [...] [...]`, or from a CSV file)
// and of the independent variable inside expressions (see model_elaborator.hpp).
#include <cmath>
#include <fstream>
#include <sstream>

#include "dsl/model_elaborator.hpp"

namespace rtigen::dsl::elab {
namespace {

// A CSV of two columns (breakpoint, value), separated by a comma (blanks around it are
// ignored); blank lines and lines starting with '#' are skipped, and so is a first line
// that is not numbers (a header). Errors name the CSV file's line and column.
void read_csv(const std::string& path, const SourceLoc& named_at, std::vector<double>& x,
              std::vector<double>& y) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(named_at, "cannot read the table file '" + path + "'");
  std::string line;
  int ln = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos || line[b] == '#') continue;
    if (static_cast<long>(x.size()) >= limits::kMaxTablePoints)
      throw Error(SourceLoc{path, ln, 1}, "the table has more than 100000 points");
    double v[2];
    std::size_t pos = b;
    bool ok = true;
    for (int k = 0; k < 2 && ok; ++k) {
      const char* s = line.c_str() + pos;
      char* end = nullptr;
      v[k] = std::strtod(s, &end);
      ok = end != s && std::isfinite(v[k]);
      if (!ok) break;
      pos = static_cast<std::size_t>(end - line.c_str());
      pos = line.find_first_not_of(" \t", pos);
      if (k == 0) {
        ok = pos != std::string::npos && line[pos] == ',';
        if (ok) pos = line.find_first_not_of(" \t", pos + 1);
        ok = ok && pos != std::string::npos;
      } else {
        ok = pos == std::string::npos;
      }
    }
    if (!ok) {
      if (first && x.empty()) {  // a header
        first = false;
        continue;
      }
      throw Error(SourceLoc{path, ln, static_cast<int>((pos == std::string::npos ? line.size() : pos) + 1)},
                  "expected two finite numbers 'breakpoint, value' on this line of the table file");
    }
    first = false;
    x.push_back(v[0]);
    y.push_back(v[1]);
  }
  if (x.empty()) throw Error(named_at, "the table file '" + path + "' has no data lines");
}

}  // namespace

void ModelElaborator::table(const Stmt& s) {
  const ast::Target& n = s.bindings[0].target;
  check_new_name(n.name, n.loc);
  const ast::Target& method = s.params[1];
  if (method.name != "linear" && method.name != "cubic")
    throw Error(method.loc, "expected 'linear' or 'cubic' after '=', found '" + method.name + "'");
  sym::Outside outside = sym::Outside::Clamp;
  const ast::Target* mode = nullptr;
  for (std::size_t i = 2; i < s.params.size(); ++i) {
    const ast::Target& o = s.params[i];
    if (o.name != "clamp" && o.name != "extrapolate")
      throw Error(o.loc, "unknown table option '" + o.name + "' (expected clamp or extrapolate)");
    if (mode) throw Error(o.loc, "the table's outside behaviour is already given ('" + mode->name + "')");
    mode = &o;
    outside = o.name == "clamp" ? sym::Outside::Clamp : sym::Outside::Extrapolate;
  }
  std::vector<double> x, y;
  std::vector<SourceLoc> xloc;
  if (!s.file.empty()) {
    read_csv(s.file, s.file_loc, x, y);
    for (std::size_t i = 0; i < x.size(); ++i) xloc.push_back(s.file_loc);
  } else {
    auto numbers = [&](const ast::Expr& e, std::vector<double>& out, const char* what,
                       std::vector<SourceLoc>* locs) {
      if (e.kind != ast::Expr::Kind::Vector)
        throw Error(e.loc, std::string("the ") + what + " are a list [a, b, ...]");
      if (static_cast<long>(e.args.size()) > limits::kMaxTablePoints)
        throw Error(e.loc, "the table has more than 100000 points");
      for (const auto& a : e.args) {
        Expr v = scalar(*a, Frame{});
        if (!fold(v))
          throw Error(start_loc(*a), std::string("the ") + what + " of a table must be constants");
        check_finite(v, start_loc(*a), std::string("a table's ") + what);
        out.push_back(g_->value(v));
        if (locs) locs->push_back(start_loc(*a));
      }
    };
    numbers(*s.lo, x, "breakpoints", &xloc);
    numbers(*s.hi, y, "values", nullptr);
    if (x.size() != y.size())
      throw Error(s.hi->loc, "the table has " + std::to_string(x.size()) + " breakpoints but " +
                                 std::to_string(y.size()) + " values");
  }
  if (x.size() < 2) throw Error(n.loc, "a table needs at least two points");
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1]))
      throw Error(xloc[i], "the breakpoints must increase strictly (breakpoint " + std::to_string(i) +
                               " is not greater than the one before)");
  sym::PiecewisePoly t = method.name == "linear" ? sym::linear_table(n.name, x, y, outside)
                                                 : sym::cubic_table(n.name, x, y, outside);
  for (double c : t.c)
    if (!std::isfinite(c)) throw Error(n.loc, "the table's coefficients overflow");
  int k = 0;
  try {
    k = g_->add_table(std::move(t));
  } catch (const std::invalid_argument&) {
    throw Error(n.loc, "a table named '" + n.name + "' exists already in this model");
  }
  m_.tables[n.name] = k;
  define(n.name, n.loc, Entry::What::Table, {}).first = k;
}

Expr ModelElaborator::clock(const SourceLoc& loc) {
  (void)loc;
  if (clock_.id == 0) clock_ = g_->variable(clock_name_);
  return clock_;
}

// The independent variable, once an expression used it, becomes the last state with
// derivative 1 (d t/d t, or d s/d s after the division by the rate).
void ModelElaborator::add_clock_state() {
  if (clock_.id == 0) return;
  m_.clock = static_cast<int>(m_.states.size());
  m_.states.push_back({clock_name_, clock_, clock_loc_, std::nullopt});
  m_.xdot.push_back(g_->one());
}

}  // namespace rtigen::dsl::elab
