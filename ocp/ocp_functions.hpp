#pragma once
// The cost and constraint functions of one model, type-erased and evaluated per stage into
// dense blocks: what the transcription (multiple_shooting.hpp) needs besides the integrator.
// Built from ocp::model_functions by the interpreter or the JIT (`of`), or from any evaluators
// with the same names (e.g. the build-time generated C of a shipped model).
//
// z = (x, u) for stage functions. Dense blocks are column-major; Hessians are filled
// completely (both triangles).
#include <string>
#include <vector>

#include <stride/codegen/evaluator.hpp>
#include <stride/ocp/model_functions.hpp>

namespace stride::ocp {

struct OcpDimensions {
  int nx = 0, nu = 0, np = 0, nr = 0, nr_terminal = 0, nh = 0;
  int nz() const { return nx + nu; }
};

class OcpFunctions {
 public:
  /// The function names OcpFunctions reads (path_constraints_jacobian only when nh > 0).
  static std::vector<std::string> required_names(int nh);

  /// `functions[i]` is the evaluator of `names[i]`; every required name must be present.
  OcpFunctions(std::string model_name, OcpDimensions dims, const std::vector<std::string>& names,
               std::vector<codegen::Evaluator> functions);

  template <Model M>
  static OcpFunctions of(const M& model, codegen::Backend backend,
                         const codegen::JitOptions& jit = {}) {
    std::vector<codegen::Function> all = model_functions(model);
    std::vector<codegen::Function> used;
    std::vector<std::string> names;
    for (const std::string& name : required_names(M::nh))
      for (const codegen::Function& f : all)
        if (f.name() == name) {
          used.push_back(f);
          names.push_back(name);
        }
    return OcpFunctions(std::string(M::name),
                        {M::nx, M::nu, M::np, M::nr, M::nr_terminal, M::nh}, names,
                        codegen::Evaluator::make(used, backend, jit));
  }

  OcpFunctions(OcpFunctions&&) = default;  // the slots point into heap buffers that a move keeps
  OcpFunctions& operator=(OcpFunctions&&) = default;
  OcpFunctions(const OcpFunctions&) = delete;
  OcpFunctions& operator=(const OcpFunctions&) = delete;

  const std::string& model_name() const { return model_name_; }
  const OcpDimensions& dims() const { return dims_; }

  /// ½ Σ wᵢ rᵢ(x, u, p)².
  double stage_cost(const double* x, const double* u, const double* p, const double* w);
  /// Cost, gradient [nz] and Gauss-Newton Hessian JᵀWJ [nz × nz] of the stage cost.
  double stage_gauss_newton(const double* x, const double* u, const double* p, const double* w,
                            double* gradient, double* hessian);
  /// ∇²_z (σ · stage cost + λ_hᵀ h) [nz × nz]; lambda_h [nh] (ignored when nh = 0).
  void stage_hessian(const double* x, const double* u, const double* p, const double* w,
                     double sigma, const double* lambda_h, double* hessian);
  /// h(x, u, p) [nh] and, if jacobian is non-null, ∂h/∂z [nh × nz].
  void path_constraints(const double* x, const double* u, const double* p, double* h,
                        double* jacobian);

  double terminal_cost(const double* x, const double* p, const double* w);
  double terminal_gauss_newton(const double* x, const double* p, const double* w,
                               double* gradient, double* hessian);
  void terminal_hessian(const double* x, const double* p, const double* w, double sigma,
                        double* hessian);

 private:

  std::string model_name_;
  OcpDimensions dims_;
  struct Slot {  // one evaluator with its output buffers (nonzeros)
    const codegen::Evaluator* f = nullptr;
    std::vector<std::vector<double>> out;
    std::vector<double*> res;
  };
  std::vector<codegen::Evaluator> functions_;
  Slot stage_residual_, stage_gauss_newton_, stage_hessian_, path_jacobian_, terminal_residual_,
      terminal_gauss_newton_, terminal_hessian_;
  std::vector<double> work_;
  Slot make_slot(const std::vector<std::string>& names, const std::string& name);
  void eval(Slot& slot, std::initializer_list<const double*> args);
};

/// Writes the nonzeros of a CCS matrix into a dense column-major [rows × cols] array (zeros
/// elsewhere); with `symmetric`, the nonzeros are a lower triangle and are mirrored.
void scatter_dense(const codegen::Sparsity& sparsity, const double* nonzeros, double* dense,
                   bool symmetric = false);

}  // namespace stride::ocp
