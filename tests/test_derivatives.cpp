// Source-transformation AD on every operation: forward and reverse Jacobians against dual
// numbers and central finite differences; Lagrangian Hessians and Gauss-Newton products
// against their definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include <stride/codegen/derivatives.hpp>
#include <stride/codegen/dual.hpp>
#include <stride/ocp/scalar_math.hpp>

namespace stride {
namespace {
using namespace codegen;  // with stride's std math visible alongside, double stays double

// A vector function of 3 inputs exercising every differentiable operation; templated, so it
// runs with double, Sym and Dual alike.
template <class T>
std::vector<T> every_operation(const T* v) {
  using stride::if_else;
  const T a = v[0], b = v[1], c = v[2];
  return {-a * b, a / b, sin(a) * cos(b), tan(a), exp(a * c), log(c), sqrt(c), pow(c, b),
          pow(a, 3.0), tanh(a * b), atan2(a, b), fabs(a) * b, fmin(a, b) * c, fmax(a, c) * b,
          if_else(a < b, a * a, b * c), sin(a * b) / (c + 2.0)};
}

Function trace_every_operation() {
  Tracer t;
  const auto v = t.input("v", 3);
  return t.function("every_operation", {{"y", every_operation(v.data())}});
}

std::vector<std::vector<double>> dense(const Sparsity& s, const std::vector<double>& nz) {
  std::vector<std::vector<double>> m(static_cast<std::size_t>(s.rows), std::vector<double>(static_cast<std::size_t>(s.cols), 0.0));
  for (int j = 0; j < s.cols; ++j)
    for (int k = s.colptr[static_cast<std::size_t>(j)]; k < s.colptr[static_cast<std::size_t>(j) + 1]; ++k)
      m[static_cast<std::size_t>(s.rowind[static_cast<std::size_t>(k)])][static_cast<std::size_t>(j)] = nz[static_cast<std::size_t>(k)];
  return m;
}

const std::vector<std::array<double, 3>> kPoints = {{0.3, -1.1, 2.5}, {-0.7, 0.4, 0.2}, {1.2, 0.9, 3.0}};

TEST(Derivatives, ForwardAndReverseJacobiansMatchDualAndFiniteDifferences) {
  const Function f = trace_every_operation();
  const Function forward = jacobian(f, 0, {0}, "jf", AdMode::Forward);
  const Function reverse = jacobian(f, 0, {0}, "jr", AdMode::Reverse);
  EXPECT_EQ(forward.output(1).sparsity, reverse.output(1).sparsity);
  for (const auto& p : kPoints) {
    const auto jf = dense(forward.output(1).sparsity, forward({{p[0], p[1], p[2]}})[1]);
    const auto jr = dense(reverse.output(1).sparsity, reverse({{p[0], p[1], p[2]}})[1]);
    Dual<3> v[3] = {Dual<3>::variable(p[0], 0), Dual<3>::variable(p[1], 1), Dual<3>::variable(p[2], 2)};
    const auto yd = every_operation(v);
    for (std::size_t i = 0; i < yd.size(); ++i)
      for (int j = 0; j < 3; ++j) {
        double plus[3] = {p[0], p[1], p[2]}, minus[3] = {p[0], p[1], p[2]};
        const double h = 1e-6;
        plus[j] += h;
        minus[j] -= h;
        const double fd = (every_operation(plus)[i] - every_operation(minus)[i]) / (2 * h);
        const double expected = yd[i].d[static_cast<std::size_t>(j)];
        EXPECT_NEAR(jf[i][static_cast<std::size_t>(j)], expected, 1e-12 * (1 + std::fabs(expected))) << "row " << i << " col " << j;
        EXPECT_NEAR(jr[i][static_cast<std::size_t>(j)], expected, 1e-12 * (1 + std::fabs(expected))) << "row " << i << " col " << j;
        EXPECT_NEAR(jf[i][static_cast<std::size_t>(j)], fd, 1e-6 * (1 + std::fabs(fd))) << "row " << i << " col " << j;
      }
  }
}

// The adjoint function is (∂y/∂v)ᵀ seed: against dual numbers, every operation, random seeds.
TEST(Derivatives, AdjointIsTheTransposedJacobianTimesTheSeed) {
  const Function f = trace_every_operation();
  const Function a = adjoint(f, 0, {0}, "adjoint_of_every_operation");
  ASSERT_EQ(a.n_in(), 2);
  EXPECT_EQ(a.input(1).name, "seed");
  EXPECT_EQ(a.output(1).name, "adjoint");
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (const auto& p : kPoints) {
    Dual<3> v[3] = {Dual<3>::variable(p[0], 0), Dual<3>::variable(p[1], 1), Dual<3>::variable(p[2], 2)};
    const auto yd = every_operation(v);
    std::vector<double> seed(yd.size());
    for (double& s : seed) s = normal(rng);
    const auto out = a({{p[0], p[1], p[2]}, seed});
    const auto value = dense(a.output(0).sparsity, out[0]);
    const auto product = dense(a.output(1).sparsity, out[1]);
    for (int j = 0; j < 3; ++j) {
      double expected = 0.0;
      for (std::size_t i = 0; i < yd.size(); ++i) expected += seed[i] * yd[i].d[static_cast<std::size_t>(j)];
      EXPECT_NEAR(product[static_cast<std::size_t>(j)][0], expected, 1e-12 * (1 + std::fabs(expected))) << "col " << j;
    }
    for (std::size_t i = 0; i < yd.size(); ++i) EXPECT_EQ(value[i][0], yd[i].v) << "row " << i;
  }
}

TEST(Derivatives, JacobianSparsityIsStructural) {
  Tracer t;
  const auto x = t.input("x", 4);
  const Function f = t.function("f", {{"y", {x[0] * x[1], sin(x[2]), x[3] - x[3], if_else(x[0] < x[1], x[2], 1.0)}}});
  const Function j = jacobian(f, 0, {0}, "j");
  const Sparsity& s = j.output(1).sparsity;
  EXPECT_EQ(s.nnz(), 4);  // y0: x0, x1; y1: x2; y2: none (x3 - x3 = 0); y3: x2 (not x0, x1)
  EXPECT_GE(s.find(0, 0), 0);
  EXPECT_GE(s.find(0, 1), 0);
  EXPECT_GE(s.find(1, 2), 0);
  EXPECT_GE(s.find(3, 2), 0);
  EXPECT_EQ(s.find(3, 0), -1);
}

TEST(Derivatives, LagrangianHessianMatchesNestedDuals) {
  // L = σ f(v) + Σ λᵢ yᵢ(v) with f = the first output squared; lower triangle only.
  Tracer t;
  const auto v = t.input("v", 3);
  const auto y = every_operation(v.data());
  const Function f = t.function("f", {{"objective", {y[0] * y[0]}}, {"constraints", y}});
  const Function h = lagrangian_hessian(f, 0, 1, {0}, "hess");
  ASSERT_EQ(h.n_in(), 3);
  const Sparsity& s = h.output(0).sparsity;
  for (int j = 0; j < s.cols; ++j)
    for (int k = s.colptr[static_cast<std::size_t>(j)]; k < s.colptr[static_cast<std::size_t>(j) + 1]; ++k)
      EXPECT_GE(s.rowind[static_cast<std::size_t>(k)], j) << "upper-triangle entry";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (const auto& p : kPoints) {
    const double sigma = 0.7;
    std::vector<double> lambda(y.size());
    for (double& l : lambda) l = uni(rng);
    const auto H = dense(s, h({{p[0], p[1], p[2]}, {sigma}, lambda})[0]);
    using D2 = Dual<3, Dual<3>>;
    D2 w[3];
    for (int i = 0; i < 3; ++i) w[i] = D2::variable(Dual<3>::variable(p[static_cast<std::size_t>(i)], i), i);
    const auto yd = every_operation(w);
    D2 L = sigma * yd[0] * yd[0];
    for (std::size_t i = 0; i < yd.size(); ++i) L += lambda[i] * yd[i];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j) {
        const double expected = L.d[static_cast<std::size_t>(i)].d[static_cast<std::size_t>(j)];
        EXPECT_NEAR(H[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], expected, 1e-10 * (1 + std::fabs(expected))) << i << "," << j;
      }
  }
}

TEST(Derivatives, GaussNewtonIsJtWJ) {
  Tracer t;
  const auto x = t.input("x", 3);
  const Function r = t.function("r", {{"r", {x[0] * x[1] - 1.0, sin(x[2]), x[0] + x[2] * x[2], x[1]}}});
  const Function gn = gauss_newton(r, 0, {0}, "gn");
  ASSERT_EQ(gn.n_in(), 2);
  ASSERT_EQ(gn.n_out(), 4);
  const std::vector<double> p = {0.4, -0.8, 1.3}, w = {2.0, 0.5, 3.0, 0.1};
  const auto out = gn({p, w});
  const auto J = dense(gn.output(1).sparsity, out[1]);
  const auto H = dense(gn.output(3).sparsity, out[3]);
  const auto res = out[0];
  for (int i = 0; i < 3; ++i) {
    double g = 0;
    for (int k = 0; k < 4; ++k) g += J[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] * w[static_cast<std::size_t>(k)] * res[static_cast<std::size_t>(k)];
    EXPECT_NEAR(out[2][static_cast<std::size_t>(i)], g, 1e-14);
    for (int j = 0; j < 3; ++j) {
      double hij = 0;
      for (int k = 0; k < 4; ++k) hij += J[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] * w[static_cast<std::size_t>(k)] * J[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
      if (i >= j) EXPECT_NEAR(H[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], hij, 1e-14) << i << "," << j;
      else EXPECT_EQ(H[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], 0.0);
    }
  }
  // x0 and x2 never meet in one residual row... except row 2: so (2,0) is structural; (2,1) is not.
  EXPECT_GE(gn.output(3).sparsity.find(2, 0), 0);
  EXPECT_EQ(gn.output(3).sparsity.find(2, 1), -1);
}

}  // namespace
}  // namespace stride
