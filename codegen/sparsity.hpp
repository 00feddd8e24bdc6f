#pragma once
// Compressed-column sparsity of a function output: the one sparsity description shared by the
// interpreter, the generated C and the JIT. Nonzeros are stored column by column, rows
// ascending within a column.
#include <utility>
#include <vector>

namespace stride::codegen {

struct Sparsity {
  int rows = 0;
  int cols = 0;
  std::vector<int> colptr;  // colptr[cols + 1]
  std::vector<int> rowind;  // rowind[nnz]

  static Sparsity dense(int rows, int cols);
  /// From (row, col) pairs, which need not be sorted but must be distinct; `order` receives,
  /// for each nonzero in compressed order, the index of its pair.
  static Sparsity from_entries(int rows, int cols, const std::vector<std::pair<int, int>>& entries,
                               std::vector<int>* order = nullptr);
  /// The compressed form exported by generated code: {rows, cols, colptr..., rowind...}.
  static Sparsity from_compressed(const int* compressed);
  std::vector<int> compressed() const;

  int nnz() const { return colptr.empty() ? 0 : colptr.back(); }
  bool is_dense() const { return nnz() == rows * cols; }
  /// Index of entry (row, col) among the nonzeros, or -1 if structurally zero.
  int find(int row, int col) const;
  bool operator==(const Sparsity& other) const = default;
};

}  // namespace stride::codegen
