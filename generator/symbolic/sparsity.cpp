#include "symbolic/sparsity.hpp"

#include <cstdint>
#include <stdexcept>

namespace rtigen::sym {

bool Sparsity::has(int row, int col) const { return index(row, col) >= 0; }

int Sparsity::index(int row, int col) const {
  if (col < 0 || col >= cols) return -1;
  for (int k = colptr[col]; k < colptr[col + 1]; ++k)
    if (rowind[k] == row) return k;
  return -1;
}

Sparsity Sparsity::dense(int rows, int cols) {
  return from_dense_mask(rows, cols, std::vector<bool>(static_cast<size_t>(rows) * cols, true));
}

Sparsity Sparsity::from_dense_mask(int rows, int cols, const std::vector<bool>& mask) {
  Sparsity s;
  s.rows = rows;
  s.cols = cols;
  s.colptr.assign(cols + 1, 0);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i)
      if (mask[static_cast<size_t>(j) * rows + i]) s.rowind.push_back(i);
    s.colptr[j + 1] = static_cast<int>(s.rowind.size());
  }
  return s;
}

Sparsity dependency_pattern(const Graph& g, const std::vector<Expr>& f,
                            const std::vector<Expr>& vars) {
  const int nv = static_cast<int>(vars.size());
  const int words = (nv + 63) / 64;
  std::uint32_t top = 0;
  for (Expr e : f) top = e.id > top ? e.id : top;
  // Column of each variable index (-1: not among vars).
  std::vector<int> column(g.num_variables(), -1);
  for (int j = 0; j < nv; ++j) {
    const Node& n = g.node(vars[j]);
    if (n.op != Op::Var) throw std::invalid_argument("dependency_pattern: not a variable");
    column[n.ivalue] = j;
  }
  // Rows are reached through data(): with no variables (words == 0, e.g. a model without
  // parameters) dep is empty and &dep[0] would bind a reference to null (UBSan).
  std::vector<std::uint64_t> dep(static_cast<size_t>(top + 1) * words, 0);
  for (std::uint32_t i = 0; i <= top; ++i) {
    const Node& n = g.node(Expr{i});
    std::uint64_t* d = dep.data() + static_cast<size_t>(i) * words;
    if (n.op == Op::Var) {
      int j = column[n.ivalue];
      if (j >= 0) d[j / 64] |= std::uint64_t(1) << (j % 64);
      continue;
    }
    int ar = op_arity(n.op);
    for (int k = 0; k < ar; ++k) {
      const std::uint64_t* s =
          dep.data() + static_cast<size_t>(k == 0 ? n.a.id : k == 1 ? n.b.id : n.c.id) * words;
      for (int w = 0; w < words; ++w) d[w] |= s[w];
    }
  }
  std::vector<bool> mask(f.size() * vars.size(), false);
  for (size_t r = 0; r < f.size(); ++r)
    for (int j = 0; j < nv; ++j)
      if (dep[static_cast<size_t>(f[r].id) * words + j / 64] >> (j % 64) & 1)
        mask[static_cast<size_t>(j) * f.size() + r] = true;
  return Sparsity::from_dense_mask(static_cast<int>(f.size()), nv, mask);
}

}  // namespace rtigen::sym
