#include <stride/integrators/cvodes.hpp>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace stride::integrators {

namespace {

// Owners of the SUNDIALS objects: each deleter calls the matching SUNDIALS destructor.
struct FreeContext {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct FreeVector {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct FreeVectorArray {
  int count = 0;
  void operator()(N_Vector* v) const { N_VDestroyVectorArray(v, count); }
};
struct FreeMatrix {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct FreeLinearSolver {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct FreeCvodeMemory {
  void operator()(void* memory) const { CVodeFree(&memory); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, FreeContext>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, FreeVector>;
using VectorArrayPtr = std::unique_ptr<N_Vector[], FreeVectorArray>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, FreeMatrix>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, FreeLinearSolver>;
using CvodeMemoryPtr = std::unique_ptr<void, FreeCvodeMemory>;

// CVODES' name of a return flag ("CV_TOO_MUCH_WORK"); the C string is malloc'ed for us.
std::string flag_name(int flag, char* (*name_of)(long) = CVodeGetReturnFlagName) {
  char* name = name_of(flag);
  std::string s = name ? name : "flag " + std::to_string(flag);
  std::free(name);
  return s;
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

bool all_finite(const double* v, int n) {
  return std::all_of(v, v + n, [](double e) { return std::isfinite(e); });
}

void check_options(const CvodesOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("CvodesOptions: " + what); };
  auto tolerance = [&](const char* name, double v, bool zero_allowed) {
    if (!std::isfinite(v) || v < 0 || (v == 0 && !zero_allowed))
      bad(std::string(name) + " = " + number(v) + " must be finite and " + (zero_allowed ? ">= 0" : "> 0"));
  };
  tolerance("relative_tolerance", o.relative_tolerance, true);
  tolerance("absolute_tolerance", o.absolute_tolerance, false);
  if (o.max_steps <= 0) bad("max_steps = " + std::to_string(o.max_steps) + " must be positive");
  const int highest = o.method == CvodesMethod::Bdf ? 5 : 12;
  if (o.max_order < 0 || o.max_order > highest)
    bad("max_order = " + std::to_string(o.max_order) + " must be 0 (the method's maximum) or 1.." +
        std::to_string(highest) + " for " + (o.method == CvodesMethod::Bdf ? "BDF" : "Adams"));
  if (o.sensitivity_relative_tolerance.has_value() != o.sensitivity_absolute_tolerance.has_value())
    bad("set both sensitivity_relative_tolerance and sensitivity_absolute_tolerance, or neither");
  if (o.sensitivity_relative_tolerance) {
    tolerance("sensitivity_relative_tolerance", *o.sensitivity_relative_tolerance, true);
    tolerance("sensitivity_absolute_tolerance", *o.sensitivity_absolute_tolerance, false);
  }
}

// What a failure flag of CVode means in terms of the options.
std::string explain(int flag, const CvodesOptions& o) {
  switch (flag) {
    case CV_TOO_MUCH_WORK: return " (max_steps = " + std::to_string(o.max_steps) + " reached)";
    case CV_TOO_MUCH_ACC: return " (the tolerances are tighter than double precision allows)";
    case CV_ERR_FAILURE: return " (repeated error-test failures, the step size became too small)";
    case CV_CONV_FAILURE: return " (repeated Newton convergence failures)";
    default: return "";
  }
}

}  // namespace

struct Cvodes::Solver {
  Solver(ContinuousDynamics dynamics, const CvodesOptions& options);

  ContinuousDynamics dynamics;
  CvodesOptions options;
  int nx, nq;                                 // nq = nx + nu + np: every direction q = (x0, u, p)
  const double* u = nullptr;                  // u[nu] of the current stage
  const double* p = nullptr;                  // p[np] of the current stage
  std::vector<double> jacobian;               // jacobian[nx × nq] = [∂f/∂x ∂f/∂u ∂f/∂p]
  // The directions integrated: only those of the blocks the caller wants (A: x0, B: u, P: p),
  // so that a caller of A and B alone (every OCP) does not pay for np more vectors.
  int ns = 0;                                 // how many, <= nq
  unsigned blocks = 0;                        // which, a Block mask; 0: not set up (completely)
  bool sensitivity_memory = false;            // CVodeSensInit ran (and CVodeSensFree has not)
  std::vector<int> column;                    // direction j's column of jacobian [nq]
  std::vector<double> absolute_tolerances;    // CVodeSensSStolerances' per-direction values [nq]
  double earliest_non_finite = 0;             // earliest t of the stage with f or ∂f non-finite
  std::string cvodes_message;                 // CVODES' last error message

  // Declared in creation order, so destroyed in reverse (CVODE memory first, context last).
  ContextPtr context;
  VectorPtr state;                            // x(t) [nx]
  VectorArrayPtr sensitivity;                 // S_j(t) [ns][nx]
  MatrixPtr matrix;                           // Newton matrix [nx × nx]
  LinearSolverPtr linear_solver;
  CvodeMemoryPtr memory;

  void begin_stage(const double* stage_u, const double* stage_p) {
    u = stage_u;
    p = stage_p;
    earliest_non_finite = std::numeric_limits<double>::infinity();
    cvodes_message.clear();
  }
  // Records a non-finite evaluation at t; the positive return value makes CVODES retry with a
  // smaller step (a recoverable failure) instead of integrating NaN.
  int non_finite_at(double t) {
    earliest_non_finite = std::min(earliest_non_finite, t);
    return 1;
  }

  // ẋ = f(x, u, p) (CVRhsFn).
  static int rhs(sunrealtype t, N_Vector x, N_Vector xdot, void* self) {
    auto& s = *static_cast<Solver*>(self);
    double* out = N_VGetArrayPointer(xdot);
    s.dynamics.rhs(N_VGetArrayPointer(x), s.u, s.p, out);
    return all_finite(out, s.nx) ? 0 : s.non_finite_at(t);
  }

  // The Newton matrix' Jacobian ∂f/∂x (CVLsJacFn): the first nx columns of [∂f/∂x ∂f/∂u ∂f/∂p].
  static int jac(sunrealtype t, N_Vector x, N_Vector, SUNMatrix J, void* self, N_Vector, N_Vector, N_Vector) {
    auto& s = *static_cast<Solver*>(self);
    s.dynamics.jacobian(N_VGetArrayPointer(x), s.u, s.p, s.jacobian.data());
    const int n = s.nx * s.nx;
    if (!all_finite(s.jacobian.data(), n)) return s.non_finite_at(t);
    std::copy_n(s.jacobian.data(), n, SUNDenseMatrix_Data(J));  // both column-major, ld = nx
    return 0;
  }

  // Ṡ_j = ∂f/∂x S_j + ∂f/∂q_j for all j (CVSensRhsFn); ∂f/∂q_j is the jacobian's column
  // column[j] for a u or p direction (column[j] >= nx), 0 for an x0 direction.
  static int sens_rhs(int ns, sunrealtype t, N_Vector x, N_Vector, N_Vector* S, N_Vector* Sdot, void* self,
                      N_Vector, N_Vector) {
    auto& s = *static_cast<Solver*>(self);
    const int nx = s.nx;
    double* J = s.jacobian.data();
    s.dynamics.jacobian(N_VGetArrayPointer(x), s.u, s.p, J);
    if (!all_finite(J, nx * s.nq)) return s.non_finite_at(t);
    for (int j = 0; j < ns; ++j) {
      const double* sj = N_VGetArrayPointer(S[j]);
      double* out = N_VGetArrayPointer(Sdot[j]);
      const int c = s.column[static_cast<std::size_t>(j)];
      if (c < nx) std::fill_n(out, nx, 0.0);
      else std::copy_n(J + c * nx, nx, out);
      for (int k = 0; k < nx; ++k)  // out += J_x[:, k] S_j[k]
        for (int i = 0; i < nx; ++i) out[i] += J[k * nx + i] * sj[k];
    }
    return 0;
  }

  // Keeps CVODES' error messages for our exceptions instead of printing them; drops warnings.
  static void on_error(int code, const char*, const char*, char* message, void* self) {
    if (code != CV_WARNING) static_cast<Solver*>(self)->cvodes_message = message;
  }

  std::string cvodes_says() const { return cvodes_message.empty() ? "" : "; CVODES: " + cvodes_message; }

  enum Block : unsigned { X0 = 1, U = 2, P = 4 };
  // Sets up the sensitivities of `wanted` (a Block mask), S(0) = [I 0 0] restricted to them. A
  // new mask reallocates CVODES' sensitivity memory (once per mask change: callers ask for
  // the same blocks stage after stage); the same mask only re-initialises it.
  template <class Check>
  void start_sensitivities(unsigned wanted, const Check& check) {
    void* m = memory.get();
    const bool same = wanted == blocks;
    if (!same) {
      if (sensitivity_memory) CVodeSensFree(m);
      sensitivity_memory = false;
      blocks = 0;
      ns = 0;
      const int nu = dynamics.nu(), np = dynamics.np();
      const struct {
        Block block;
        int first, count;
      } all[] = {{X0, 0, nx}, {U, nx, nu}, {P, nx + nu, np}};
      for (const auto& b : all)
        if (wanted & b.block)
          for (int i = 0; i < b.count; ++i) column[static_cast<std::size_t>(ns++)] = b.first + i;
    }
    for (int j = 0; j < ns; ++j) {  // S(0) = [I 0 0]
      double* sj = N_VGetArrayPointer(sensitivity[j]);
      std::fill_n(sj, nx, 0.0);
      if (const int c = column[static_cast<std::size_t>(j)]; c < nx) sj[c] = 1.0;
    }
    if (same) {
      check(CVodeSensReInit(m, CV_STAGGERED, sensitivity.get()), "CVodeSensReInit");
      return;
    }
    check(CVodeSensInit(m, ns, CV_STAGGERED, sens_rhs, sensitivity.get()), "CVodeSensInit");
    sensitivity_memory = true;
    if (options.sensitivity_relative_tolerance)
      check(CVodeSensSStolerances(m, *options.sensitivity_relative_tolerance, absolute_tolerances.data()),
            "CVodeSensSStolerances");
    else
      check(CVodeSensEEtolerances(m), "CVodeSensEEtolerances");
    check(CVodeSetSensErrCon(m, options.sensitivity_error_control), "CVodeSetSensErrCon");
    blocks = wanted;  // only once all of it is set: after a failure the next stage starts over
  }
};

Cvodes::Solver::Solver(ContinuousDynamics dynamics_in, const CvodesOptions& options_in)
    : dynamics(std::move(dynamics_in)),
      options(options_in),
      nx(dynamics.nx()),
      nq(dynamics.nx() + dynamics.nu() + dynamics.np()),
      jacobian(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nq)),
      column(static_cast<std::size_t>(nq)),
      absolute_tolerances(static_cast<std::size_t>(nq), options.sensitivity_absolute_tolerance.value_or(0.0)) {
  const std::string who = "cvodes on " + dynamics.model_name() + ": ";
  auto created = [&](const void* object, const char* what) {
    if (!object) throw std::runtime_error(who + what + " failed (out of memory?)" + cvodes_says());
  };
  auto check = [&](int flag, const char* call, char* (*name_of)(long) = CVodeGetReturnFlagName) {
    if (flag < 0) throw std::runtime_error(who + call + " failed with " + flag_name(flag, name_of) + cvodes_says());
  };

  SUNContext c = nullptr;
  if (SUNContext_Create(nullptr, &c) != 0) throw std::runtime_error(who + "SUNContext_Create failed");
  context.reset(c);
  state.reset(N_VNew_Serial(nx, c));
  created(state.get(), "N_VNew_Serial");
  // The fused vector operations: CVODES then updates all sensitivity vectors in one call per
  // operation instead of one call per vector (clones inherit them).
  check(N_VEnableFusedOps_Serial(state.get(), SUNTRUE), "N_VEnableFusedOps_Serial");
  sensitivity = VectorArrayPtr(N_VCloneVectorArray(nq, state.get()), FreeVectorArray{nq});
  created(sensitivity.get(), "N_VCloneVectorArray");
  matrix.reset(SUNDenseMatrix(nx, nx, c));
  created(matrix.get(), "SUNDenseMatrix");
  linear_solver.reset(SUNLinSol_Dense(state.get(), matrix.get(), c));
  created(linear_solver.get(), "SUNLinSol_Dense");
  memory.reset(CVodeCreate(options.method == CvodesMethod::Bdf ? CV_BDF : CV_ADAMS, c));
  created(memory.get(), "CVodeCreate");
  void* m = memory.get();

  check(CVodeSetErrHandlerFn(m, on_error, this), "CVodeSetErrHandlerFn");
  N_VConst(0.0, state.get());
  check(CVodeInit(m, rhs, 0.0, state.get()), "CVodeInit");
  check(CVodeSetUserData(m, this), "CVodeSetUserData");
  check(CVodeSStolerances(m, options.relative_tolerance, options.absolute_tolerance), "CVodeSStolerances");
  check(CVodeSetMaxNumSteps(m, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.max_order > 0) check(CVodeSetMaxOrd(m, options.max_order), "CVodeSetMaxOrd");
  check(CVodeSetLinearSolver(m, linear_solver.get(), matrix.get()), "CVodeSetLinearSolver", CVodeGetLinReturnFlagName);
  check(CVodeSetJacFn(m, jac), "CVodeSetJacFn", CVodeGetLinReturnFlagName);
}


Cvodes::Cvodes(ContinuousDynamics dynamics, const CvodesOptions& options)
    : Integrator(dynamics.model_name(), dynamics.nx(), dynamics.nu(), dynamics.np()) {
  check_options(options);
  solver_ = std::make_unique<Solver>(std::move(dynamics), options);
}

Cvodes::~Cvodes() = default;

const CvodesOptions& Cvodes::options() const { return solver_->options; }

void Cvodes::step(int stage, double h, const double* x, const double* u, const double* p, double* x_next,
                  const Sensitivities* sensitivities) {
  Solver& s = *solver_;
  void* m = s.memory.get();
  const int n = nx();
  unsigned wanted = 0;  // a Solver::Block mask of the non-empty blocks asked for
  if (sensitivities) {
    if (sensitivities->A) wanted |= Solver::X0;
    if (sensitivities->B && nu() > 0) wanted |= Solver::U;
    if (sensitivities->P && np() > 0) wanted |= Solver::P;
  }
  auto fail = [&](const std::string& what) {
    throw IntegrationError(stage, std::string(name()) + " on " + model_name() + ": " + what + s.cvodes_says());
  };
  auto check = [&](int flag, const char* call) {
    if (flag < 0) fail(std::string(call) + " failed with " + flag_name(flag));
  };

  s.begin_stage(u, p);
  std::copy_n(x, n, N_VGetArrayPointer(s.state.get()));
  check(CVodeReInit(m, 0.0, s.state.get()), "CVodeReInit");  // t from 0: F is time-invariant
  if (wanted)
    s.start_sensitivities(wanted, check);
  else if (s.sensitivity_memory)
    check(CVodeSensToggleOff(m), "CVodeSensToggleOff");  // a plain simulation integrates x only
  check(CVodeSetStopTime(m, h), "CVodeSetStopTime");  // never step past h

  sunrealtype t = 0;
  if (const int flag = CVode(m, h, s.state.get(), &t, CV_NORMAL); flag < 0) {
    std::string what = "CVode failed with " + flag_name(flag) + explain(flag, s.options) + " at t = " + number(t) +
                       " of h = " + number(h);
    if (std::isfinite(s.earliest_non_finite))
      what += "; the model's dynamics (or their Jacobian) were non-finite at t = " + number(s.earliest_non_finite);
    fail(what);
  }
  std::copy_n(N_VGetArrayPointer(s.state.get()), n, x_next);
  if (!wanted) return;

  check(CVodeGetSens(m, &t, s.sensitivity.get()), "CVodeGetSens");
  // Direction j is column column[j] of [A B P], each column-major [nx × ·].
  double* const out[] = {sensitivities->A, sensitivities->B, sensitivities->P};
  for (int j = 0; j < s.ns; ++j) {
    const int c = s.column[static_cast<std::size_t>(j)];
    const int block = c < n ? 0 : c < n + nu() ? 1 : 2, first = block == 0 ? 0 : block == 1 ? n : n + nu();
    std::copy_n(N_VGetArrayPointer(s.sensitivity[j]), n, out[block] + (c - first) * n);
  }
}

}  // namespace stride::integrators
