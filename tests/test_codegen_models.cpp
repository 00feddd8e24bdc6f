// Every shipped model through the whole code generator: the interpreter, the build-time
// generated C and the JIT agree to round-off; Jacobians, Gauss-Newton products and
// Lagrangian Hessians agree with dual numbers (nested for second derivatives) and with
// central finite differences; sparsity patterns are exactly the structural nonzeros.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <tuple>

#include <stride/codegen/dual.hpp>
#include <stride/codegen/jit.hpp>
#include "model_samples.hpp"
#include <stride/catalogue/generated.hpp>
#include <stride/catalogue/registry.hpp>
#include <stride/ocp/model_functions.hpp>

namespace stride::models {

using catalogue::find_model;
using catalogue::generated_function;
namespace {

using codegen::Dual;
using codegen::Function;
using codegen::Sparsity;
using Matrix = std::vector<std::vector<double>>;

Matrix dense(const Sparsity& s, const std::vector<double>& nz) {
  Matrix m(static_cast<std::size_t>(s.rows), std::vector<double>(static_cast<std::size_t>(s.cols), 0.0));
  for (int j = 0; j < s.cols; ++j)
    for (int k = s.colptr[static_cast<std::size_t>(j)]; k < s.colptr[static_cast<std::size_t>(j) + 1]; ++k)
      m[static_cast<std::size_t>(s.rowind[static_cast<std::size_t>(k)])][static_cast<std::size_t>(j)] = nz[static_cast<std::size_t>(k)];
  return m;
}

// |a - b| <= tol * max(1, |b|), with a message naming what is compared.
void expect_close(double a, double b, double tol, const std::string& what) {
  EXPECT_LE(std::fabs(a - b), tol * std::max(1.0, std::fabs(b))) << what << ": " << a << " vs " << b;
}

// The arguments of a model function at a point: inputs are recognised by name.
template <class M>
struct Arguments {
  Point<M> point;
  std::vector<double> stage_weights, terminal_weights, lambda_dynamics, lambda_path;
  double sigma = 0.8;

  explicit Arguments(std::mt19937& rng) : point(random_point(M{}, rng)) {
    auto fill = [&](std::vector<double>& v, int n, double lo, double hi) {
      v.resize(static_cast<std::size_t>(n));
      for (double& e : v) e = uniform(rng, lo, hi);
    };
    fill(stage_weights, M::nr, 0.5, 2.0);
    fill(terminal_weights, M::nr_terminal, 0.5, 2.0);
    fill(lambda_dynamics, M::nx, -1.0, 1.0);
    fill(lambda_path, M::nh, -1.0, 1.0);
  }

  std::vector<std::vector<double>> for_function(const Function& f) const {
    const bool terminal = f.name().starts_with("terminal");
    const bool dynamics = f.name().starts_with("dynamics");
    std::vector<std::vector<double>> args;
    for (const auto& in : f.inputs()) {
      if (in.name == "x") args.emplace_back(point.x.begin(), point.x.end());
      else if (in.name == "u") args.emplace_back(point.u.begin(), point.u.end());
      else if (in.name == "p") args.emplace_back(point.p.begin(), point.p.end());
      else if (in.name == "weights") args.push_back(terminal ? terminal_weights : stage_weights);
      else if (in.name == "sigma") args.push_back({sigma});
      else if (in.name == "lambda") args.push_back(dynamics ? lambda_dynamics : lambda_path);
      else if (in.name == "h") args.push_back({0.05});
      else ADD_FAILURE() << "unexpected input " << in.name << " of " << f.name();
    }
    return args;
  }
};

// Model functions, traced once per model type, and their JIT build.
template <class M>
struct Traced {
  std::vector<Function> functions = find_model(M::name).functions();
  codegen::JitResult jit = codegen::jit_compile(functions);
  const Function& get(const std::string& name) const {
    for (const Function& f : functions)
      if (f.name() == name) return f;
    throw std::invalid_argument("no function " + name);
  }
  static const Traced& instance() {
    static const Traced traced;
    return traced;
  }
};

// ---- the templated functions evaluated with any scalar, on z = (x, u) and the point's p ---

template <class M, class T>
std::vector<T> dynamics(const std::vector<T>& z, const Point<M>& pt) {
  const std::vector<T> p(pt.p.begin(), pt.p.end());
  std::vector<T> out(M::nx);
  M{}.dynamics(z.data(), z.data() + M::nx, p.data(), out.data());
  return out;
}
template <class M, class T>
std::vector<T> stage_residual(const std::vector<T>& z, const Point<M>& pt) {
  const std::vector<T> p(pt.p.begin(), pt.p.end());
  std::vector<T> out(M::nr);
  M{}.stage_residual(z.data(), z.data() + M::nx, p.data(), out.data());
  return out;
}
template <class M, class T>
std::vector<T> path_constraints(const std::vector<T>& z, const Point<M>& pt) {
  const std::vector<T> p(pt.p.begin(), pt.p.end());
  std::vector<T> out(M::nh);
  M{}.path_constraints(z.data(), z.data() + M::nx, p.data(), out.data());
  return out;
}
template <class M, class T>
std::vector<T> terminal_residual(const std::vector<T>& z, const Point<M>& pt) {
  const std::vector<T> p(pt.p.begin(), pt.p.end());
  std::vector<T> out(M::nr_terminal);
  M{}.terminal_residual(z.data(), p.data(), out.data());
  return out;
}

template <class M>
std::vector<double> stage_z(const Point<M>& pt) {
  std::vector<double> z(pt.x.begin(), pt.x.end());
  z.insert(z.end(), pt.u.begin(), pt.u.end());
  return z;
}
template <class M>
std::vector<double> terminal_z(const Point<M>& pt) {
  return std::vector<double>(pt.x.begin(), pt.x.end());
}

// Jacobian of g at z by Dual<N> (N = z.size()) — the independent reference.
template <int N, class G>
Matrix dual_jacobian(G&& g, const std::vector<double>& z) {
  std::vector<Dual<N>> zd;
  for (int j = 0; j < N; ++j) zd.push_back(Dual<N>::variable(z[static_cast<std::size_t>(j)], j));
  const auto y = g(zd);
  Matrix J(y.size(), std::vector<double>(N));
  for (std::size_t i = 0; i < y.size(); ++i)
    for (int j = 0; j < N; ++j) J[i][static_cast<std::size_t>(j)] = y[i].d[static_cast<std::size_t>(j)];
  return J;
}

// Jacobian by central finite differences of the double evaluation.
template <class G>
Matrix fd_jacobian(G&& g, const std::vector<double>& z, double h = 1e-6) {
  const std::size_t m = g(z).size();
  Matrix J(m, std::vector<double>(z.size()));
  for (std::size_t j = 0; j < z.size(); ++j) {
    std::vector<double> plus = z, minus = z;
    plus[j] += h;
    minus[j] -= h;
    const auto yp = g(plus), ym = g(minus);
    for (std::size_t i = 0; i < m; ++i) J[i][j] = (yp[i] - ym[i]) / (2 * h);
  }
  return J;
}

// Hessian of a scalar l(z) by nested duals.
template <int N, class L>
Matrix dual_hessian(L&& l, const std::vector<double>& z) {
  using D2 = Dual<N, Dual<N>>;
  std::vector<D2> zd(N);
  for (int j = 0; j < N; ++j) zd[static_cast<std::size_t>(j)] = D2::variable(Dual<N>::variable(z[static_cast<std::size_t>(j)], j), j);
  const D2 value = l(zd);
  Matrix H(N, std::vector<double>(N));
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) H[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = value.d[static_cast<std::size_t>(i)].d[static_cast<std::size_t>(j)];
  return H;
}

// Hessian as central finite differences of the Dual<N> gradient of l.
template <int N, class L>
Matrix fd_of_dual_gradient(L&& l, const std::vector<double>& z, double h = 1e-6) {
  auto gradient = [&](const std::vector<double>& at) {
    std::vector<Dual<N>> zd;
    for (int j = 0; j < N; ++j) zd.push_back(Dual<N>::variable(at[static_cast<std::size_t>(j)], j));
    const Dual<N> v = l(zd);
    return std::vector<double>(v.d.begin(), v.d.end());
  };
  return fd_jacobian(gradient, z, h);
}

void expect_matrix_close(const Matrix& a, const Matrix& b, double tol, const std::string& what,
                         bool lower_only = false) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < a[i].size() && (!lower_only || j <= i); ++j)
      expect_close(a[i][j], b[i][j], tol, what + "(" + std::to_string(i) + "," + std::to_string(j) + ")");
}

// Which inputs (columns of z) each output node depends on through differentiable paths —
// an independent structural analysis of the traced graph.
std::vector<std::vector<bool>> dependencies(const Function& f, const std::vector<int>& wrt) {
  const codegen::Graph& g = f.graph();
  std::map<std::pair<int, int>, int> column;
  int n = 0;
  for (int i : wrt)
    for (int e = 0; e < f.input(i).size; ++e) column[{i, e}] = n++;
  std::vector<std::vector<bool>> dep(g.size(), std::vector<bool>(static_cast<std::size_t>(n), false));
  for (std::size_t id = 0; id < g.size(); ++id) {
    const codegen::Node& node = g.node(static_cast<codegen::NodeId>(id));
    using codegen::Op;
    if (node.op == Op::Input) {
      if (auto it = column.find({node.a, node.b}); it != column.end()) dep[id][static_cast<std::size_t>(it->second)] = true;
      continue;
    }
    if (node.op == Op::Sign || node.op == Op::Lt || node.op == Op::Le || node.op == Op::Eq || node.op == Op::Ne) continue;
    for (codegen::NodeId operand : {node.op == Op::IfElse ? -1 : node.a, node.b, node.c})
      if (operand >= 0)
        for (int k = 0; k < n; ++k)
          if (dep[static_cast<std::size_t>(operand)][static_cast<std::size_t>(k)]) dep[id][static_cast<std::size_t>(k)] = true;
  }
  std::vector<std::vector<bool>> out;
  for (codegen::NodeId id : f.output(0).nonzeros) out.push_back(dep[static_cast<std::size_t>(id)]);
  return out;
}

void expect_structural(const Function& jac, const std::vector<int>& wrt) {
  const auto dep = dependencies(jac, wrt);
  const Sparsity& s = jac.output(1).sparsity;
  ASSERT_EQ(static_cast<int>(dep.size()), s.rows);
  for (int i = 0; i < s.rows; ++i)
    for (int j = 0; j < s.cols; ++j)
      EXPECT_EQ(s.find(i, j) >= 0, bool(dep[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]))
          << jac.name() << " entry (" << i << "," << j << ")";
}

template <class M>
class CodegenModel : public ::testing::Test {};

TYPED_TEST_SUITE(CodegenModel, testing::ShippedModels, testing::ModelName);

constexpr int kPoints = 3;

TYPED_TEST(CodegenModel, InterpreterGeneratedCodeAndJitAgree) {
  using M = TypeParam;
  const auto& traced = Traced<M>::instance();
  std::mt19937 rng(11);
  for (int trial = 0; trial < kPoints; ++trial) {
    const Arguments<M> args(rng);
    for (std::size_t k = 0; k < traced.functions.size(); ++k) {
      const Function& f = traced.functions[k];
      const auto generated = generated_function(M::name, f.name());
      const auto& jit = traced.jit.functions[k];
      ASSERT_EQ(jit.name(), f.name());
      for (int j = 0; j < f.n_out(); ++j) {
        EXPECT_EQ(generated.output_sparsity()[static_cast<std::size_t>(j)], f.output(j).sparsity) << f.name();
        EXPECT_EQ(jit.output_sparsity()[static_cast<std::size_t>(j)], f.output(j).sparsity) << f.name();
      }
      const auto a = args.for_function(f);
      const auto interpreted = f(a), compiled = generated(a), jitted = jit(a);
      for (int j = 0; j < f.n_out(); ++j)
        for (std::size_t e = 0; e < interpreted[static_cast<std::size_t>(j)].size(); ++e) {
          const std::string what = f.name() + " output " + std::to_string(j) + "[" + std::to_string(e) + "]";
          const double ref = interpreted[static_cast<std::size_t>(j)][e];
          expect_close(compiled[static_cast<std::size_t>(j)][e], ref, 1e-12, what + " generated");
          expect_close(jitted[static_cast<std::size_t>(j)][e], ref, 1e-12, what + " JIT");
        }
    }
  }
}

TYPED_TEST(CodegenModel, JacobiansMatchDualsAndFiniteDifferences) {
  using M = TypeParam;
  constexpr int n = M::nx + M::nu;
  const auto& traced = Traced<M>::instance();
  std::mt19937 rng(12);
  for (int trial = 0; trial < kPoints; ++trial) {
    const Arguments<M> args(rng);
    const auto& pt = args.point;
    const auto z = stage_z(pt), zN = terminal_z(pt);

    auto check = [&](const std::string& name, int output, auto&& g, const std::vector<double>& at, auto n_tag) {
      constexpr int N = decltype(n_tag)::value;
      const Function& f = traced.get(name);
      const Matrix J = dense(f.output(output).sparsity, f(args.for_function(f))[static_cast<std::size_t>(output)]);
      expect_matrix_close(J, dual_jacobian<N>(g, at), 1e-6, name + " vs dual");
      expect_matrix_close(J, fd_jacobian(g, at), 1e-6, name + " vs finite differences");
    };
    using NStage = std::integral_constant<int, n>;
    using NTerminal = std::integral_constant<int, M::nx>;
    check("dynamics_jacobian", 1, [&](const auto& v) { return dynamics<M>(v, pt); }, z, NStage{});
    check("stage_gauss_newton", 1, [&](const auto& v) { return stage_residual<M>(v, pt); }, z, NStage{});
    check("terminal_gauss_newton", 1, [&](const auto& v) { return terminal_residual<M>(v, pt); }, zN, NTerminal{});
    if constexpr (M::nh > 0)
      check("path_constraints_jacobian", 1, [&](const auto& v) { return path_constraints<M>(v, pt); }, z, NStage{});

    // Gauss-Newton gradient JᵀWr and Hessian JᵀWJ from the dual Jacobian of the residual.
    const Function& gn = traced.get("stage_gauss_newton");
    const auto out = gn(args.for_function(gn));
    const Matrix Jr = dual_jacobian<n>([&](const auto& v) { return stage_residual<M>(v, pt); }, z);
    const auto r = stage_residual<M>(z, pt);
    const Matrix H = dense(gn.output(3).sparsity, out[3]);
    for (int i = 0; i < n; ++i) {
      double g = 0;
      for (int k = 0; k < M::nr; ++k) g += Jr[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] * args.stage_weights[static_cast<std::size_t>(k)] * r[static_cast<std::size_t>(k)];
      expect_close(out[2][static_cast<std::size_t>(i)], g, 1e-10, "stage gradient " + std::to_string(i));
      for (int j = 0; j <= i; ++j) {
        double h = 0;
        for (int k = 0; k < M::nr; ++k) h += Jr[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] * args.stage_weights[static_cast<std::size_t>(k)] * Jr[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
        expect_close(H[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], h, 1e-10, "JᵀWJ(" + std::to_string(i) + "," + std::to_string(j) + ")");
      }
    }
  }
}

TYPED_TEST(CodegenModel, JacobianSparsityIsTheStructuralDependency) {
  using M = TypeParam;
  const auto& traced = Traced<M>::instance();
  expect_structural(traced.get("dynamics_jacobian"), {0, 1});
  expect_structural(traced.get("stage_gauss_newton"), {0, 1});
  expect_structural(traced.get("terminal_gauss_newton"), {0});
  if constexpr (M::nh > 0) expect_structural(traced.get("path_constraints_jacobian"), {0, 1});
}

TYPED_TEST(CodegenModel, LagrangianHessiansMatchNestedDualsAndFiniteDifferences) {
  using M = TypeParam;
  constexpr int n = M::nx + M::nu;
  const auto& traced = Traced<M>::instance();
  std::mt19937 rng(13);
  // Union of the numerically nonzero entries over all points, per Hessian.
  std::map<std::string, std::vector<std::vector<bool>>> seen;
  for (int trial = 0; trial < kPoints; ++trial) {
    const Arguments<M> args(rng);
    const auto& pt = args.point;

    auto check = [&](const std::string& name, auto&& lagrangian, const std::vector<double>& at, auto n_tag) {
      constexpr int N = decltype(n_tag)::value;
      const Function& f = traced.get(name);
      const Sparsity& s = f.output(0).sparsity;
      const Matrix H = dense(s, f(args.for_function(f))[0]);
      const Matrix reference = dual_hessian<N>(lagrangian, at);
      expect_matrix_close(H, reference, 1e-6, name + " vs nested duals", true);
      expect_matrix_close(H, fd_of_dual_gradient<N>(lagrangian, at), 1e-6, name + " vs finite differences", true);
      auto& mask = seen.try_emplace(name, N, std::vector<bool>(N, false)).first->second;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j <= i; ++j) {
          const bool nonzero = reference[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] != 0.0;
          if (nonzero) mask[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = true;
          EXPECT_TRUE(!nonzero || s.find(i, j) >= 0) << name << ": nonzero (" << i << "," << j << ") outside the pattern";
        }
    };
    using NStage = std::integral_constant<int, n>;
    using NTerminal = std::integral_constant<int, M::nx>;
    check("dynamics_hessian", [&](const auto& v) {
      const auto f = dynamics<M>(v, pt);
      typename std::decay_t<decltype(v)>::value_type l = 0.0;
      for (int i = 0; i < M::nx; ++i) l += args.lambda_dynamics[static_cast<std::size_t>(i)] * f[static_cast<std::size_t>(i)];
      return l;
    }, stage_z(pt), NStage{});
    check("stage_hessian", [&](const auto& v) {
      const auto r = stage_residual<M>(v, pt);
      const auto h = path_constraints<M>(v, pt);
      typename std::decay_t<decltype(v)>::value_type l = 0.0;
      for (int i = 0; i < M::nr; ++i) l += args.sigma * 0.5 * args.stage_weights[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)];
      for (int i = 0; i < M::nh; ++i) l += args.lambda_path[static_cast<std::size_t>(i)] * h[static_cast<std::size_t>(i)];
      return l;
    }, stage_z(pt), NStage{});
    check("terminal_hessian", [&](const auto& v) {
      const auto r = terminal_residual<M>(v, pt);
      typename std::decay_t<decltype(v)>::value_type l = 0.0;
      for (int i = 0; i < M::nr_terminal; ++i) l += args.sigma * 0.5 * args.terminal_weights[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)];
      return l;
    }, terminal_z(pt), NTerminal{});
  }
  // The pattern has no spurious entries: each was nonzero at some random point.
  for (const auto& [name, mask] : seen) {
    const Sparsity& s = traced.get(name).output(0).sparsity;
    for (int j = 0; j < s.cols; ++j)
      for (int k = s.colptr[static_cast<std::size_t>(j)]; k < s.colptr[static_cast<std::size_t>(j) + 1]; ++k)
        EXPECT_TRUE(mask[static_cast<std::size_t>(s.rowind[static_cast<std::size_t>(k)])][static_cast<std::size_t>(j)])
            << name << ": pattern entry (" << s.rowind[static_cast<std::size_t>(k)] << "," << j << ") was zero at every point";
  }
}

}  // namespace
}  // namespace stride::models
