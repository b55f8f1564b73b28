// The condensing's register-tiled products (product_kernels.hpp).
#include "emit/product_kernels.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace rtigen::emit {
namespace {

constexpr int kMaxRows = 8;   // rows of a tile (more columns, fewer rows gained nothing on x86)
constexpr int kMaxSums = 8;   // entries of a tile: the sums held in registers

// The row blocks of an m-row C: as few blocks of at most kMaxRows as there can be,
// as equal as they can be (15 rows: 4, 4, 4, 3), so no block is a short remainder.
std::vector<int> row_blocks(int m) {
  std::vector<int> rows;
  const int blocks = (m + kMaxRows - 1) / kMaxRows;
  for (int b = 0, left = m; b < blocks; ++b) {
    const int r = (left + (blocks - b) - 1) / (blocks - b);
    rows.push_back(r);
    left -= r;
  }
  return rows;
}

// One tile: rows i0 .. i0 + r - 1 and q columns of C from the column `col` (a C
// expression); sum t = row + r * column is the local c<t>.
void emit_tile(std::ostringstream& o, const ProductShape& s, int i0, int r, int q,
               const std::string& col, const std::string& ind) {
  const int nsum = r * q;
  const std::string at = i0 ? " + " + std::to_string(i0) : std::string();
  o << ind << "a = A" << at << ";\n"
    << ind << "b = B + " << s.k << " * " << col << ";\n"
    << ind << "c = C + " << s.m << " * " << col << at << ";\n"
    << ind << "if (add) {\n";
  for (int t = 0; t < nsum; ++t)
    o << ind << "  c" << t << " = c[" << t % r + s.m * (t / r) << "];\n";
  o << ind << "} else {\n" << ind << " ";
  for (int t = 0; t < nsum; ++t) o << " c" << t << " =";
  o << " 0;\n" << ind << "}\n"
    << ind << "for (l = 0; l < " << s.k << "; ++l, a += " << s.m << ") {\n";
  o << ind << "  rti_real ";
  for (int c = 0; c < q; ++c)
    o << (c ? ", " : "") << "b" << c << " = b[l" << (c ? " + " + std::to_string(s.k * c) : "") << "]";
  o << ";\n";
  for (int t = 0; t < nsum; ++t)
    o << ind << "  c" << t << " += a[" << t % r << "] * b" << t / r << ";\n";
  o << ind << "}\n";
  for (int t = 0; t < nsum; ++t)
    o << ind << "c[" << t % r + s.m * (t / r) << "] = c" << t << ";\n";
}

void emit_kernel(std::ostringstream& o, const ProductShape& s) {
  if (s.m < 0 || s.n < 0 || s.k < 0)
    throw std::invalid_argument("product_kernels: negative size in " + s.name);
  o << "/* C = A B (add: C + A B) for A " << s.m << " x " << s.k << " and B " << s.k << " x " << s.n
    << ", column-major. */\n"
    << "static void rti_mul_" << s.name
    << "(const rti_real *A, const rti_real *B, rti_int add, rti_real *C)\n{\n";
  if (s.m == 0 || s.n == 0) {
    o << "  (void)A;\n  (void)B;\n  (void)add;\n  (void)C;\n}\n\n";
    return;
  }
  if (s.k == 0) {  // no terms: C stays (add) or is zero
    o << "  rti_int i;\n  (void)A;\n  (void)B;\n  for (i = 0; !add && i < " << s.m * s.n
      << "; ++i) C[i] = 0;\n}\n\n";
    return;
  }
  const std::vector<int> rows = row_blocks(s.m);
  const int q = std::min(s.n, std::max(1, kMaxSums / rows.front()));
  const int loops = s.n / q, rest = s.n % q;
  o << "  rti_int l" << (loops > 1 ? ", j" : "") << ";\n"
    << "  const rti_real *a, *b;\n  rti_real *c";
  for (int t = 0; t < rows.front() * q; ++t) o << ", c" << t;
  o << ";\n";
  auto tiles = [&](int qq, const std::string& col, const std::string& ind) {
    for (size_t b = 0, i0 = 0; b < rows.size(); i0 += rows[b], ++b)
      emit_tile(o, s, static_cast<int>(i0), rows[b], qq, col, ind);
  };
  if (loops > 1) {
    o << "  for (j = 0; j < " << loops * q << "; j += " << q << ") {\n";
    tiles(q, "j", "    ");
    o << "  }\n";
  } else {
    tiles(q, "0", "  ");
  }
  if (rest > 0) tiles(rest, std::to_string(loops * q), "  ");
  o << "}\n\n";
}

}  // namespace

std::string product_kernels(const std::vector<ProductShape>& shapes) {
  std::ostringstream o;
  for (const ProductShape& s : shapes) emit_kernel(o, s);
  return o.str();
}

std::vector<ProductShape> condensing_shapes(int nx, int nu, bool mhe, int nyn) {
  std::vector<ProductShape> s = {
      {"xux", nx, nu, nx}, {"xxx", nx, nx, nx}, {"uxx", nu, nx, nx}, {"uux", nu, nu, nx}};
  if (mhe) {
    s.push_back({"xyx", nx, nyn, nx});
    s.push_back({"uyx", nu, nyn, nx});
  }
  return s;
}

}  // namespace rtigen::emit
