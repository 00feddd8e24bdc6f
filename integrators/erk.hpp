#pragma once
// Fixed-step explicit Runge–Kutta, traced through the code generator: the whole discrete map
// F(x, u, p; h), M substeps of the Butcher table, is one expression graph, so its Jacobian is
// the exact derivative of the discretised map (not of the ODE), and it compiles to straight
// C like any other function.
#include <memory>
#include <string>
#include <vector>

#include <stride/codegen/derivatives.hpp>
#include <stride/codegen/evaluator.hpp>
#include <stride/integrators/butcher_table.hpp>
#include <stride/integrators/integrator.hpp>
#include <stride/ocp/model_functions.hpp>

namespace stride::integrators {

struct ErkOptions {
  ButcherTable table = ButcherTable::rk4();
  int substeps = 1;  // M: the stage [0, h] is split into M steps of h / M
  codegen::Backend backend = codegen::Backend::Jit;
};

/// The traced map, inputs (x, u, p, h[1]), output x_next: M steps of the table.
template <ocp::Model M>
codegen::Function erk_map(const M& model, const ButcherTable& table, int substeps,
                          const std::string& name = "erk_step") {
  static_assert(ocp::check_model<M>());
  using codegen::Sym;
  table.validate();
  if (substeps < 1) throw std::invalid_argument("erk: substeps = " + std::to_string(substeps) + ", needs >= 1");
  codegen::Tracer t;
  const auto x = t.input("x", M::nx), u = t.input("u", M::nu), p = t.input("p", M::np);
  const Sym dt = t.input("h", 1)[0] / static_cast<double>(substeps);
  const int s = table.stages();
  std::vector<Sym> state = x;
  std::vector<std::vector<Sym>> k(static_cast<std::size_t>(s));
  for (int step = 0; step < substeps; ++step) {
    for (int i = 0; i < s; ++i) {
      std::vector<Sym> stage_state = state;  // x + dt Σ_j a_ij k_j
      for (int j = 0; j < i; ++j)
        if (const double a = table.coefficient(i, j); a != 0.0)
          for (int e = 0; e < M::nx; ++e)
            stage_state[static_cast<std::size_t>(e)] += (dt * a) * k[static_cast<std::size_t>(j)][static_cast<std::size_t>(e)];
      k[static_cast<std::size_t>(i)] = ocp::traced_output(M::name, "dynamics", "xdot", M::nx, [&](Sym* out) {
        model.dynamics(stage_state.data(), u.data(), p.data(), out);
      });
    }
    for (int i = 0; i < s; ++i)  // x + dt Σ_i b_i k_i
      if (const double b = table.b[static_cast<std::size_t>(i)]; b != 0.0)
        for (int e = 0; e < M::nx; ++e)
          state[static_cast<std::size_t>(e)] += (dt * b) * k[static_cast<std::size_t>(i)][static_cast<std::size_t>(e)];
  }
  return t.function(name, {{"x_next", state}});
}

class Erk : public Integrator {
 public:
  /// `step` = erk_map(...), `step_jacobian` = its jacobian w.r.t. (x, u, p).
  Erk(std::string model_name, int nx, int nu, int np, ErkOptions options,
      const codegen::Function& step, const codegen::Function& step_jacobian);

  std::string_view name() const override { return "erk"; }
  bool has_hessian() const override { return true; }
  const ErkOptions& options() const { return options_; }

 protected:
  void step(int stage, double h, const double* x, const double* u, const double* p, double* x_next,
            const Sensitivities* sensitivities) override;
  /// Traces and compiles ∇²(μᵀF) on first use (it costs a compile the Gauss-Newton path never needs).
  void step_hessian(int stage, double h, const double* x, const double* u, const double* p,
                    const double* mu, double* H) override;

 private:
  ErkOptions options_;
  codegen::Function step_function_;
  std::unique_ptr<codegen::Evaluator> hessian_;
  std::vector<double> hessian_work_, hessian_nonzeros_;
  codegen::Evaluator step_, jacobian_;
  codegen::Sparsity sparsity_;    // of ∂x_next/∂(x, u, p) [nx × (nx + nu + np)]
  std::vector<double> work_;      // [max work size]
  std::vector<double> nonzeros_;  // [nnz]
};

template <ocp::Model M>
std::unique_ptr<Erk> make_erk(const M& model, const ErkOptions& options = {}) {
  const codegen::Function f = erk_map(model, options.table, options.substeps);
  return std::make_unique<Erk>(std::string(M::name), M::nx, M::nu, M::np, options, f,
                               codegen::jacobian(f, 0, {0, 1, 2}, "erk_step_jacobian"));
}

}  // namespace stride::integrators
