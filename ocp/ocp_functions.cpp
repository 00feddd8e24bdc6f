#include <stride/ocp/ocp_functions.hpp>

#include <algorithm>
#include <stdexcept>

namespace stride::ocp {

void scatter_dense(const codegen::Sparsity& sparsity, const double* nonzeros, double* dense,
                   bool symmetric) {
  const int rows = sparsity.rows;
  std::fill(dense, dense + static_cast<std::size_t>(rows) * static_cast<std::size_t>(sparsity.cols), 0.0);
  for (int col = 0; col < sparsity.cols; ++col)
    for (int k = sparsity.colptr[static_cast<std::size_t>(col)];
         k < sparsity.colptr[static_cast<std::size_t>(col) + 1]; ++k) {
      const int row = sparsity.rowind[static_cast<std::size_t>(k)];
      dense[col * rows + row] = nonzeros[k];
      if (symmetric) dense[row * rows + col] = nonzeros[k];
    }
}

std::vector<std::string> OcpFunctions::required_names(int nh) {
  std::vector<std::string> names = {"stage_residual",    "stage_gauss_newton",
                                    "stage_hessian",     "terminal_residual",
                                    "terminal_gauss_newton", "terminal_hessian"};
  if (nh > 0) names.push_back("path_constraints_jacobian");
  return names;
}

OcpFunctions::OcpFunctions(std::string model_name, OcpDimensions dims,
                           const std::vector<std::string>& names,
                           std::vector<codegen::Evaluator> functions)
    : model_name_(std::move(model_name)), dims_(dims), functions_(std::move(functions)) {
  if (names.size() != functions_.size())
    throw std::invalid_argument("OcpFunctions(" + model_name_ + "): " + std::to_string(names.size()) +
                                " names for " + std::to_string(functions_.size()) + " functions");
  stage_residual_ = make_slot(names, "stage_residual");
  stage_gauss_newton_ = make_slot(names, "stage_gauss_newton");
  stage_hessian_ = make_slot(names, "stage_hessian");
  terminal_residual_ = make_slot(names, "terminal_residual");
  terminal_gauss_newton_ = make_slot(names, "terminal_gauss_newton");
  terminal_hessian_ = make_slot(names, "terminal_hessian");
  if (dims_.nh > 0) path_jacobian_ = make_slot(names, "path_constraints_jacobian");
  int work = 0;
  for (const codegen::Evaluator& f : functions_) work = std::max(work, f.work_size());
  work_.resize(static_cast<std::size_t>(work));
}

OcpFunctions::Slot OcpFunctions::make_slot(const std::vector<std::string>& names,
                                           const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end())
    throw std::invalid_argument("OcpFunctions(" + model_name_ + "): no function '" + name + "'");
  Slot slot;
  slot.f = &functions_[static_cast<std::size_t>(it - names.begin())];
  for (const codegen::Sparsity& s : slot.f->output_sparsity())
    slot.out.emplace_back(static_cast<std::size_t>(s.nnz()));
  for (std::vector<double>& o : slot.out) slot.res.push_back(o.data());
  return slot;
}

void OcpFunctions::eval(Slot& slot, std::initializer_list<const double*> args) {
  slot.f->eval(args.begin(), slot.res.data(), work_.data());
}

namespace {
// ½ Σ wᵢ rᵢ² of dense residual nonzeros r [n].
double half_weighted_squares(const double* r, const double* w, int n) {
  double cost = 0.0;
  for (int i = 0; i < n; ++i) cost += 0.5 * w[i] * r[i] * r[i];
  return cost;
}
}  // namespace

double OcpFunctions::stage_cost(const double* x, const double* u, const double* p,
                                const double* w) {
  eval(stage_residual_, {x, u, p});
  return half_weighted_squares(stage_residual_.out[0].data(), w, dims_.nr);
}

double OcpFunctions::stage_gauss_newton(const double* x, const double* u, const double* p,
                                        const double* w, double* gradient, double* hessian) {
  Slot& s = stage_gauss_newton_;
  eval(s, {x, u, p, w});
  const auto& sp = s.f->output_sparsity();
  scatter_dense(sp[2], s.out[2].data(), gradient);
  scatter_dense(sp[3], s.out[3].data(), hessian, true);
  return half_weighted_squares(s.out[0].data(), w, dims_.nr);
}

void OcpFunctions::stage_hessian(const double* x, const double* u, const double* p,
                                 const double* w, double sigma, const double* lambda_h,
                                 double* hessian) {
  Slot& s = stage_hessian_;
  if (dims_.nh > 0)
    eval(s, {x, u, p, w, &sigma, lambda_h});
  else
    eval(s, {x, u, p, w, &sigma});
  scatter_dense(s.f->output_sparsity()[0], s.out[0].data(), hessian, true);
}

void OcpFunctions::path_constraints(const double* x, const double* u, const double* p, double* h,
                                    double* jacobian) {
  if (dims_.nh == 0) return;
  Slot& s = path_jacobian_;
  eval(s, {x, u, p});
  std::copy(s.out[0].begin(), s.out[0].end(), h);  // h is dense
  if (jacobian) scatter_dense(s.f->output_sparsity()[1], s.out[1].data(), jacobian);
}

double OcpFunctions::terminal_cost(const double* x, const double* p, const double* w) {
  eval(terminal_residual_, {x, p});
  return half_weighted_squares(terminal_residual_.out[0].data(), w, dims_.nr_terminal);
}

double OcpFunctions::terminal_gauss_newton(const double* x, const double* p, const double* w,
                                           double* gradient, double* hessian) {
  Slot& s = terminal_gauss_newton_;
  eval(s, {x, p, w});
  const auto& sp = s.f->output_sparsity();
  scatter_dense(sp[2], s.out[2].data(), gradient);
  scatter_dense(sp[3], s.out[3].data(), hessian, true);
  return half_weighted_squares(s.out[0].data(), w, dims_.nr_terminal);
}

void OcpFunctions::terminal_hessian(const double* x, const double* p, const double* w,
                                    double sigma, double* hessian) {
  Slot& s = terminal_hessian_;
  eval(s, {x, p, w, &sigma});
  scatter_dense(s.f->output_sparsity()[0], s.out[0].data(), hessian, true);
}

}  // namespace stride::ocp
