#pragma once
#include <stdexcept>
#include <string>

namespace stride::codegen {

template <class Eval>
std::vector<std::vector<double>> evaluate_dense(const std::string& name,
                                                const std::vector<int>& input_sizes,
                                                const std::vector<Sparsity>& outputs,
                                                int work_size, const Eval& eval,
                                                const std::vector<std::vector<double>>& args) {
  if (args.size() != input_sizes.size())
    throw std::invalid_argument(name + ": called with " + std::to_string(args.size()) +
                                " arguments, expects " + std::to_string(input_sizes.size()));
  std::vector<const double*> arg_ptrs;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (static_cast<int>(args[i].size()) != input_sizes[i])
      throw std::invalid_argument(name + ": argument " + std::to_string(i) + " has " +
                                  std::to_string(args[i].size()) + " entries, expects " +
                                  std::to_string(input_sizes[i]));
    arg_ptrs.push_back(args[i].data());
  }
  std::vector<std::vector<double>> results;
  std::vector<double*> res_ptrs;
  for (const Sparsity& s : outputs) results.emplace_back(static_cast<std::size_t>(s.nnz()));
  for (auto& r : results) res_ptrs.push_back(r.data());
  std::vector<double> work(static_cast<std::size_t>(work_size));
  eval(arg_ptrs.data(), res_ptrs.data(), work.data());
  return results;
}

}  // namespace stride::codegen
