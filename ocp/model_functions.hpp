#pragma once
// Traces a model's templated functions into codegen Functions and derives their exact
// derivatives: the set of functions that integrators and solvers evaluate and that
// `stride codegen` emits. Derivatives are with respect to (x, u) for stage functions and x
// for terminal ones; the stage cost is ½ Σ wᵢ rᵢ², the terminal cost ½ Σ wᵢ r_Nᵢ².
//
//   name                       inputs                         outputs
//   dynamics                   x, u, p                        xdot
//   dynamics_jacobian          x, u, p                        xdot, jacobian [nx x (nx+nu)]
//   dynamics_hessian           x, u, p, lambda[nx]            hessian of λᵀf, lower
//   stage_residual             x, u, p                        r
//   stage_gauss_newton         x, u, p, weights               r, jacobian, gradient JᵀWr, hessian JᵀWJ
//   stage_hessian              x, u, p, weights, sigma[, lambda[nh]]   hessian of σ cost + λᵀh
//   path_constraints           x, u, p                        h               (if nh > 0)
//   path_constraints_jacobian  x, u, p                        h, jacobian     (if nh > 0)
//   terminal_residual          x, p                           r_N
//   terminal_gauss_newton      x, p, weights                  r_N, jacobian, gradient, hessian
//   terminal_hessian           x, p, weights, sigma           hessian of σ terminal cost
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <stride/codegen/derivatives.hpp>
#include <stride/codegen/function.hpp>
#include <stride/ocp/model.hpp>

namespace stride::ocp {

/// A model function that misbehaved while being traced (wrote past its outputs, left one
/// unassigned).
class ModelError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Calls `fill(out)` on an output array of `size` traced values followed by guard cells, and
/// checks that exactly the `size` outputs were assigned.
template <class Fill>
std::vector<codegen::Sym> traced_output(std::string_view model, std::string_view function,
                                        std::string_view output, int size, Fill&& fill) {
  constexpr int kGuardCells = 16;
  std::vector<codegen::Sym> out(static_cast<std::size_t>(size), codegen::Sym::unassigned());
  out.resize(static_cast<std::size_t>(size + kGuardCells), codegen::Sym::guard());
  fill(out.data());
  const std::string where = "model " + std::string(model) + ": " + std::string(function);
  for (int k = size; k < size + kGuardCells; ++k)
    if (!out[static_cast<std::size_t>(k)].is_guard())
      throw ModelError(where + " wrote " + std::string(output) + "[" + std::to_string(k) +
                       "], past its " + std::to_string(size) + " outputs");
  for (int k = 0; k < size; ++k)
    if (out[static_cast<std::size_t>(k)].is_unassigned())
      throw ModelError(where + " left " + std::string(output) + "[" + std::to_string(k) +
                       "] unassigned");
  out.resize(static_cast<std::size_t>(size));
  return out;
}

template <class M>
std::vector<codegen::Function> model_functions(const M& model) {
  static_assert(check_model<M>());
  using codegen::Sym;
  constexpr int nx = M::nx, nu = M::nu, np = M::np, nr = M::nr, nrn = M::nr_terminal, nh = M::nh;
  const std::string_view name = M::name;
  std::vector<codegen::Function> fs;

  {  // dynamics and its derivatives
    codegen::Tracer t;
    const auto x = t.input("x", nx), u = t.input("u", nu), p = t.input("p", np);
    auto xdot = traced_output(name, "dynamics", "xdot", nx, [&](Sym* out) {
      model.dynamics(x.data(), u.data(), p.data(), out);
    });
    codegen::Function f = t.function("dynamics", {{"xdot", xdot}});
    fs.push_back(f);
    fs.push_back(codegen::jacobian(f, 0, {0, 1}, "dynamics_jacobian"));
    fs.push_back(codegen::lagrangian_hessian(f, -1, 0, {0, 1}, "dynamics_hessian"));
  }
  {  // stage cost and path constraints
    codegen::Tracer t;
    const auto x = t.input("x", nx), u = t.input("u", nu), p = t.input("p", np);
    const auto w = t.input("weights", nr);
    auto r = traced_output(name, "stage_residual", "r", nr, [&](Sym* out) {
      model.stage_residual(x.data(), u.data(), p.data(), out);
    });
    auto h = traced_output(name, "path_constraints", "h", nh, [&](Sym* out) {
      model.path_constraints(x.data(), u.data(), p.data(), out);
    });
    Sym cost = 0.0;
    for (int i = 0; i < nr; ++i) cost += 0.5 * w[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)];
    const codegen::Function objective = t.function("stage_objective", {{"cost", {cost}}, {"h", h}});
    const codegen::Function residual = t.function("stage_residual", {{"r", r}});
    // The residual function does not read the weights: drop that input from its signature.
    fs.push_back(codegen::Function("stage_residual", residual.shared_graph(),
                                   {residual.input(0), residual.input(1), residual.input(2)},
                                   residual.outputs()));
    fs.push_back(codegen::gauss_newton(fs.back(), 0, {0, 1}, "stage_gauss_newton"));
    fs.push_back(codegen::lagrangian_hessian(objective, 0, nh > 0 ? 1 : -1, {0, 1}, "stage_hessian"));
    if constexpr (nh > 0) {
      const codegen::Function hf("path_constraints", residual.shared_graph(),
                                 {residual.input(0), residual.input(1), residual.input(2)},
                                 {codegen::Function::Output{"h", codegen::Sparsity::dense(nh, 1), objective.output(1).nonzeros}});
      fs.push_back(hf);
      fs.push_back(codegen::jacobian(hf, 0, {0, 1}, "path_constraints_jacobian"));
    }
  }
  {  // terminal cost
    codegen::Tracer t;
    const auto x = t.input("x", nx), p = t.input("p", np);
    const auto w = t.input("weights", nrn);
    auto r = traced_output(name, "terminal_residual", "r", nrn, [&](Sym* out) {
      model.terminal_residual(x.data(), p.data(), out);
    });
    Sym cost = 0.0;
    for (int i = 0; i < nrn; ++i) cost += 0.5 * w[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)];
    const codegen::Function objective = t.function("terminal_objective", {{"cost", {cost}}});
    const codegen::Function residual = t.function("terminal_residual", {{"r", r}});
    fs.push_back(codegen::Function("terminal_residual", residual.shared_graph(),
                                   {residual.input(0), residual.input(1)}, residual.outputs()));
    fs.push_back(codegen::gauss_newton(fs.back(), 0, {0}, "terminal_gauss_newton"));
    fs.push_back(codegen::lagrangian_hessian(objective, 0, -1, {0}, "terminal_hessian"));
  }
  return fs;
}

}  // namespace stride::ocp
