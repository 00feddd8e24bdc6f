#pragma once
// A run-time check of a model: its functions evaluated with doubles and traced (the graph that
// derivatives, generated C and the JIT are made from) must agree. They disagree when the model's
// math resolves differently for the two scalars — the classic case is a model outside namespace
// stride calling unqualified abs(x): for double that is C's int abs(int), which truncates, while
// the traced abs is exact (write `using namespace stride::math;` in the model's namespace,
// ocp/scalar_math.hpp). check_model (ocp/model.hpp) checks the interface at compile time; this
// checks the values.
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <stride/codegen/compiled_function.hpp>
#include <stride/codegen/tape.hpp>
#include <stride/ocp/model_functions.hpp>
#include <stride/ocp/ocp_functions.hpp>

namespace stride::ocp {

struct ModelCheckOptions {
  int points = 20;                   // random points
  unsigned seed = 1;
  double lower = -1.0, upper = 1.0;  // every input uniform in [lower, upper]
  double tolerance = 1e-10;          // relative to max(1, |value|)
};

/// Evaluates dynamics, stage_residual, path_constraints and terminal_residual with doubles and
/// through their traced graphs at random points; throws ModelError naming the function, the
/// output, the point and both values at the first disagreement. Outputs that are not finite
/// with doubles (outside the model's domain) are skipped.
template <class M>
void check_traced_matches_double(const M& model, const ModelCheckOptions& options = {}) {
  constexpr int nx = M::nx, nu = M::nu, np = M::np, nr = M::nr, nrn = M::nr_terminal, nh = M::nh;
  const std::vector<codegen::Function> functions = model_functions(model);
  const auto tape_of = [&](const std::string& name) {
    return codegen::Tape(*std::find_if(functions.begin(), functions.end(),
                                       [&](const codegen::Function& f) { return f.name() == name; }));
  };
  const codegen::Tape dynamics = tape_of("dynamics"), stage = tape_of("stage_residual"),
                      terminal = tape_of("terminal_residual");
  const std::optional<codegen::Tape> path =
      nh > 0 ? std::optional<codegen::Tape>(tape_of("path_constraints")) : std::nullopt;
  // The first output of `tape` at `args`, dense.
  const auto traced = [](const codegen::Tape& tape, const std::vector<std::vector<double>>& args) {
    const std::vector<std::vector<double>> nonzeros = codegen::evaluate_dense(
        "model check", tape.input_sizes(), tape.output_sparsity(), tape.work_size(),
        [&](const double* const* a, double* const* r, double* w) { tape.eval(a, r, w); }, args);
    const codegen::Sparsity& s = tape.output_sparsity()[0];
    std::vector<double> dense(static_cast<std::size_t>(s.rows) * static_cast<std::size_t>(s.cols));
    scatter_dense(s, nonzeros[0].data(), dense.data());
    return dense;
  };
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> uniform(options.lower, options.upper);
  const auto random = [&](int n) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (double& e : v) e = uniform(rng);
    return v;
  };
  const auto describe = [](const char* name, const std::vector<double>& v) {
    std::string s = std::string(name) + " = (";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s + ")";
  };
  for (int point = 0; point < options.points; ++point) {
    const std::vector<double> x = random(nx), u = random(nu), p = random(np);
    const auto compare = [&](const std::string& function, const std::vector<double>& with_doubles,
                             const std::vector<double>& with_tracing) {
      for (std::size_t i = 0; i < with_doubles.size(); ++i) {
        const double a = with_doubles[i], b = with_tracing[i];
        if (!std::isfinite(a)) continue;
        if (std::abs(a - b) <= options.tolerance * std::max(1.0, std::abs(a))) continue;
        throw ModelError("model " + std::string(M::name) + ": " + function + " output " + std::to_string(i) + " is " +
                         std::to_string(a) + " with doubles but " + std::to_string(b) +
                         " traced, at " + describe("x", x) + ", " + describe("u", u) + ", " + describe("p", p) +
                         ": its math resolves differently for double (outside namespace stride, write `using "
                         "namespace stride::math;` so that abs, min, max… are stride's)");
      }
    };
    std::vector<double> out(static_cast<std::size_t>(std::max({nx, nr, nrn, nh, 1})));
    model.dynamics(x.data(), u.data(), p.data(), out.data());
    compare("dynamics", {out.begin(), out.begin() + nx}, traced(dynamics, {x, u, p}));
    model.stage_residual(x.data(), u.data(), p.data(), out.data());
    compare("stage_residual", {out.begin(), out.begin() + nr}, traced(stage, {x, u, p}));
    if constexpr (nh > 0) {
      model.path_constraints(x.data(), u.data(), p.data(), out.data());
      compare("path_constraints", {out.begin(), out.begin() + nh}, traced(*path, {x, u, p}));
    }
    model.terminal_residual(x.data(), p.data(), out.data());
    compare("terminal_residual", {out.begin(), out.begin() + nrn}, traced(terminal, {x, p}));
  }
}

}  // namespace stride::ocp
