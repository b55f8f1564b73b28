#include "mm_reader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace rtigen::qp {
namespace {

std::string where(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

double to_number(const std::string& tok, const std::string& file, int line) {
  if (tok == "inf" || tok == "+inf" || tok == "Inf") return std::numeric_limits<double>::infinity();
  if (tok == "-inf" || tok == "-Inf") return -std::numeric_limits<double>::infinity();
  const char* b = tok.c_str();
  char* e = nullptr;
  errno = 0;
  double v = std::strtod(b, &e);
  if (e == b || *e != '\0' || std::isnan(v))
    throw ParseError(file, line, "not a number: '" + tok + "'");
  return v;
}

int to_size(const std::string& tok, const std::string& file, int line) {
  double v = to_number(tok, file, line);
  if (!(v >= 0 && v <= 1e6) || v != std::floor(v))
    throw ParseError(file, line, "bad size '" + tok + "'");
  return static_cast<int>(v);
}

}  // namespace

ParseError::ParseError(const std::string& file, int line, const std::string& what)
    : std::runtime_error(where(file, line) + ": " + what), line_(line) {}

MarosMeszarosProblem parse_maros_meszaros(const std::string& text, const std::string& file) {
  MarosMeszarosProblem p;
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    std::string s;
    while (std::getline(in, s)) lines.push_back(s);
  }
  size_t i = 0;
  bool have_n = false, have_m = false;
  int n_line = 0;  // where n is set, for the messages about the problem's size
  std::set<std::string> seen;
  auto next_nonempty = [&]() {
    while (i < lines.size() && split(lines[i]).empty()) ++i;
  };
  // header
  for (;;) {
    next_nonempty();
    if (i >= lines.size()) throw ParseError(file, static_cast<int>(i), "unexpected end of file in the header");
    auto t = split(lines[i]);
    int ln = static_cast<int>(i) + 1;
    if (t.size() == 1) break;  // first block name
    if (t.size() != 2) throw ParseError(file, ln, "expected 'key value'");
    if (t[0] == "name") p.name = t[1];
    else if (t[0] == "n") { p.n = to_size(t[1], file, ln); have_n = true; n_line = ln; }
    else if (t[0] == "m") { p.m = to_size(t[1], file, ln); have_m = true; }
    else if (t[0] == "objective_constant") p.objective_constant = to_number(t[1], file, ln);
    else if (t[0] == "optimal_cost") p.optimal_cost = to_number(t[1], file, ln);
    else throw ParseError(file, ln, "unknown key '" + t[0] + "'");
    if (!std::isfinite(p.objective_constant)) throw ParseError(file, ln, "objective_constant must be finite");
    ++i;
  }
  if (!have_n || !have_m) throw ParseError(file, static_cast<int>(i) + 1, "'n' and 'm' must precede the blocks");
  if (p.n < 1) throw ParseError(file, n_line, "n must be at least 1");
  if (static_cast<double>(p.n) * p.n + static_cast<double>(p.m) * p.n > 5e7)
    throw ParseError(file, n_line, "problem too large for the dense solver");
  const int n = p.n, m = p.m;
  std::vector<int> p_lines;  // the line of each row of P, for the symmetry check's message
  // The block grows row by row, once each row is read: the memory it takes is bounded by
  // the file's length, whatever sizes the header claims.
  auto read_block = [&](std::vector<double>& dst, int rows, int cols, bool allow_inf,
                        const std::string& bname) {
    dst.clear();
    for (int r = 0; r < rows; ++r) {
      if (cols == 0) break;
      next_nonempty();
      if (i >= lines.size())
        throw ParseError(file, static_cast<int>(lines.size()), "unexpected end of file in block " + bname);
      int ln = static_cast<int>(i) + 1;
      auto t = split(lines[i]);
      if (static_cast<int>(t.size()) != cols)
        throw ParseError(file, ln, "block " + bname + ": expected " + std::to_string(cols) +
                                       " numbers, found " + std::to_string(t.size()));
      for (int c = 0; c < cols; ++c) {
        double v = to_number(t[c], file, ln);
        if (!allow_inf && !std::isfinite(v)) throw ParseError(file, ln, "block " + bname + ": infinite entry");
        dst.push_back(v);
      }
      if (bname == "P") p_lines.push_back(ln);
      ++i;
    }
  };
  for (;;) {
    next_nonempty();
    if (i >= lines.size()) break;
    auto t = split(lines[i]);
    int ln = static_cast<int>(i) + 1;
    if (t.size() != 1) throw ParseError(file, ln, "expected a block name");
    const std::string b = t[0];
    if (seen.count(b)) throw ParseError(file, ln, "block " + b + " given twice");
    seen.insert(b);
    ++i;
    if (b == "P") read_block(p.P, n, n, false, b);
    else if (b == "q") read_block(p.q, 1, n, false, b);
    else if (b == "A") read_block(p.A, m, n, false, b);
    else if (b == "l") read_block(p.l, 1, m, true, b);
    else if (b == "u") read_block(p.u, 1, m, true, b);
    else if (b == "lb") read_block(p.lb, 1, n, true, b);
    else if (b == "ub") read_block(p.ub, 1, n, true, b);
    else throw ParseError(file, ln, "unknown block '" + b + "'");
  }
  for (const char* b : {"P", "q", "A", "l", "u", "lb", "ub"})
    if (!seen.count(b)) {
      if (m == 0 && (std::string(b) == "A" || std::string(b) == "l" || std::string(b) == "u")) continue;
      throw ParseError(file, static_cast<int>(lines.size()), std::string("missing block ") + b);
    }
  p.A.resize(static_cast<size_t>(m) * n);
  p.l.resize(m, -std::numeric_limits<double>::infinity());
  p.u.resize(m, std::numeric_limits<double>::infinity());
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < r; ++c) {
      const double a = p.P[static_cast<size_t>(r) * n + c], b = p.P[static_cast<size_t>(c) * n + r];
      if (std::fabs(a - b) > 1e-12 * (1 + std::fabs(a)))
        throw ParseError(file, p_lines[r], "P is not symmetric: row " + std::to_string(r + 1) +
                                               ", column " + std::to_string(c + 1) +
                                               " differs from its transpose");
    }
  return p;
}

MarosMeszarosProblem read_maros_meszaros(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ParseError(path, 0, "read error");
  return parse_maros_meszaros(ss.str(), path);
}

}  // namespace rtigen::qp
