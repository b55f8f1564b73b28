#pragma once
// Structural sparsity: which outputs can depend on which inputs.
#include <vector>

#include "symbolic/graph.hpp"

namespace rtigen::sym {

// Compressed column storage pattern of a rows x cols matrix.
struct Sparsity {
  int rows = 0, cols = 0;
  std::vector<int> colptr;  // size cols + 1
  std::vector<int> rowind;  // size nnz, increasing within a column
  int nnz() const { return colptr.empty() ? 0 : colptr.back(); }
  bool has(int row, int col) const;
  int index(int row, int col) const;  // position in rowind, or -1
  static Sparsity dense(int rows, int cols);
  static Sparsity from_dense_mask(int rows, int cols, const std::vector<bool>& mask_colmajor);
};

// Dependency pattern of f on vars by propagating variable sets through the DAG
// (an over-approximation of the Jacobian's nonzeros, exact for structural zeros).
Sparsity dependency_pattern(const Graph& g, const std::vector<Expr>& f,
                            const std::vector<Expr>& vars);

}  // namespace rtigen::sym
