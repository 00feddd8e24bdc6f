#include <stride/codegen/sparsity.hpp>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace stride::codegen {

Sparsity Sparsity::dense(int rows, int cols) {
  Sparsity s{rows, cols, {}, {}};
  s.colptr.resize(static_cast<std::size_t>(cols) + 1);
  for (int j = 0; j <= cols; ++j) s.colptr[static_cast<std::size_t>(j)] = j * rows;
  s.rowind.reserve(static_cast<std::size_t>(rows * cols));
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) s.rowind.push_back(i);
  return s;
}

Sparsity Sparsity::from_entries(int rows, int cols, const std::vector<std::pair<int, int>>& entries,
                                std::vector<int>* order) {
  std::vector<int> perm(entries.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::sort(perm.begin(), perm.end(), [&](int a, int b) {
    const auto& ea = entries[static_cast<std::size_t>(a)];
    const auto& eb = entries[static_cast<std::size_t>(b)];
    return ea.second != eb.second ? ea.second < eb.second : ea.first < eb.first;
  });
  Sparsity s{rows, cols, std::vector<int>(static_cast<std::size_t>(cols) + 1, 0), {}};
  for (std::size_t k = 0; k < perm.size(); ++k) {
    const auto [r, c] = entries[static_cast<std::size_t>(perm[k])];
    if (r < 0 || r >= rows || c < 0 || c >= cols)
      throw std::invalid_argument("Sparsity: entry (" + std::to_string(r) + ", " +
                                  std::to_string(c) + ") outside " + std::to_string(rows) + "x" +
                                  std::to_string(cols));
    if (k > 0 && entries[static_cast<std::size_t>(perm[k - 1])] == entries[static_cast<std::size_t>(perm[k])])
      throw std::invalid_argument("Sparsity: duplicate entry (" + std::to_string(r) + ", " +
                                  std::to_string(c) + ")");
    s.rowind.push_back(r);
    ++s.colptr[static_cast<std::size_t>(c) + 1];
  }
  for (int j = 0; j < cols; ++j)
    s.colptr[static_cast<std::size_t>(j) + 1] += s.colptr[static_cast<std::size_t>(j)];
  if (order) *order = std::move(perm);
  return s;
}

Sparsity Sparsity::from_compressed(const int* c) {
  Sparsity s{c[0], c[1], {}, {}};
  s.colptr.assign(c + 2, c + 2 + s.cols + 1);
  s.rowind.assign(c + 3 + s.cols, c + 3 + s.cols + s.colptr.back());
  return s;
}

std::vector<int> Sparsity::compressed() const {
  std::vector<int> c{rows, cols};
  c.insert(c.end(), colptr.begin(), colptr.end());
  c.insert(c.end(), rowind.begin(), rowind.end());
  return c;
}

int Sparsity::find(int row, int col) const {
  if (col < 0 || col >= cols) return -1;
  const auto begin = rowind.begin() + colptr[static_cast<std::size_t>(col)];
  const auto end = rowind.begin() + colptr[static_cast<std::size_t>(col) + 1];
  const auto it = std::lower_bound(begin, end, row);
  return (it != end && *it == row) ? static_cast<int>(it - rowind.begin()) : -1;
}

}  // namespace stride::codegen
