#include <stride/integrators/continuous_dynamics.hpp>

#include <algorithm>

namespace stride::integrators {

ContinuousDynamics::ContinuousDynamics(std::string model_name, int nx, int nu, int np,
                                       std::vector<codegen::Evaluator> evaluators)
    : model_name_(std::move(model_name)),
      nx_(nx),
      nu_(nu),
      np_(np),
      f_(std::move(evaluators.at(0))),
      jac_(std::move(evaluators.at(1))),
      jac_sparsity_(jac_.output_sparsity().at(1)) {
  work_.resize(static_cast<std::size_t>(std::max(f_.work_size(), jac_.work_size())));
  nonzeros_.resize(static_cast<std::size_t>(jac_sparsity_.nnz()));
}

void ContinuousDynamics::rhs(const double* x, const double* u, const double* p, double* xdot) const {
  const double* arg[] = {x, u, p};
  double* res[] = {xdot};
  f_.eval(arg, res, work_.data());
}

void ContinuousDynamics::jacobian(const double* x, const double* u, const double* p, double* jacobian) const {
  const double* arg[] = {x, u, p};
  double* res[] = {nullptr, nonzeros_.data()};
  jac_.eval(arg, res, work_.data());
  const int rows = jac_sparsity_.rows;
  std::fill(jacobian, jacobian + static_cast<std::size_t>(rows) * static_cast<std::size_t>(jac_sparsity_.cols), 0.0);
  for (int j = 0; j < jac_sparsity_.cols; ++j)
    for (int k = jac_sparsity_.colptr[static_cast<std::size_t>(j)]; k < jac_sparsity_.colptr[static_cast<std::size_t>(j) + 1]; ++k)
      jacobian[static_cast<std::size_t>(j * rows + jac_sparsity_.rowind[static_cast<std::size_t>(k)])] = nonzeros_[static_cast<std::size_t>(k)];
}

}  // namespace stride::integrators
