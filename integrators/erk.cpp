#include <stride/integrators/erk.hpp>

#include <algorithm>

#include <stride/platform/stopwatch.hpp>

namespace stride::integrators {

namespace {
codegen::Evaluator single(const codegen::Function& f, codegen::Backend backend) {
  return std::move(codegen::Evaluator::make({f}, backend).front());
}
}  // namespace

Erk::Erk(std::string model_name, int nx, int nu, int np, ErkOptions options,
         const codegen::Function& step, const codegen::Function& step_jacobian)
    : Integrator(std::move(model_name), nx, nu, np),
      options_(std::move(options)),
      step_function_(step),
      step_(single(step, options_.backend)),
      jacobian_(single(step_jacobian, options_.backend)),
      sparsity_(jacobian_.output_sparsity().at(1)),
      work_(static_cast<std::size_t>(std::max(step_.work_size(), jacobian_.work_size()))),
      nonzeros_(static_cast<std::size_t>(sparsity_.nnz())) {}

void Erk::step(int, double h, const double* x, const double* u, const double* p, double* x_next,
               const Sensitivities* sensitivities) {
  const double* arg[] = {x, u, p, &h};
  if (!sensitivities) {
    double* res[] = {x_next};
    step_.eval(arg, res, work_.data());
    return;
  }
  double* res[] = {x_next, nonzeros_.data()};
  jacobian_.eval(arg, res, work_.data());
  // Scatter the nonzeros of [A B P] into the caller's column-major matrices.
  double* blocks[3] = {sensitivities->A, sensitivities->B, sensitivities->P};
  const int widths[3] = {nx(), nu(), np()};
  for (int m = 0; m < 3; ++m)
    if (blocks[m]) std::fill(blocks[m], blocks[m] + nx() * widths[m], 0.0);
  for (int col = 0, block = 0, first = 0; col < sparsity_.cols; ++col) {
    while (col - first >= widths[block]) first += widths[block++];
    double* target = blocks[block];
    if (!target) continue;
    const int local = col - first;
    for (int k = sparsity_.colptr[static_cast<std::size_t>(col)]; k < sparsity_.colptr[static_cast<std::size_t>(col) + 1]; ++k)
      target[local * nx() + sparsity_.rowind[static_cast<std::size_t>(k)]] = nonzeros_[static_cast<std::size_t>(k)];
  }
}

void Erk::step_hessian(int, double h, const double* x, const double* u, const double* p,
                       const double* mu, double* H) {
  if (!hessian_) {
    const platform::CompileScope compiling;  // traced, differentiated and compiled now: not solve time
    const codegen::Function f =
        codegen::lagrangian_hessian(step_function_, -1, 0, {0, 1}, "erk_step_hessian");
    hessian_ = std::make_unique<codegen::Evaluator>(single(f, options_.backend));
    hessian_work_.resize(static_cast<std::size_t>(hessian_->work_size()));
    hessian_nonzeros_.resize(static_cast<std::size_t>(hessian_->output_sparsity().at(0).nnz()));
  }
  const double* arg[] = {x, u, p, &h, mu};
  double* res[] = {hessian_nonzeros_.data()};
  hessian_->eval(arg, res, hessian_work_.data());
  const codegen::Sparsity& s = hessian_->output_sparsity()[0];
  const int nz = nx() + nu();
  std::fill(H, H + nz * nz, 0.0);
  for (int col = 0; col < s.cols; ++col)  // lower triangle, mirrored
    for (int k = s.colptr[static_cast<std::size_t>(col)]; k < s.colptr[static_cast<std::size_t>(col) + 1]; ++k) {
      const int row = s.rowind[static_cast<std::size_t>(k)];
      H[col * nz + row] = H[row * nz + col] = hessian_nonzeros_[static_cast<std::size_t>(k)];
    }
}

}  // namespace stride::integrators
