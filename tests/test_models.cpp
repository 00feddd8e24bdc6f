// The shipped models in double (their physics), with codegen::Dual (derivatives against
// central finite differences) and with codegen::Sym (every output assigned, the trace
// evaluates to the double result).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include <stride/codegen/dual.hpp>
#include <stride/codegen/graph.hpp>
#include <stride/codegen/sym.hpp>
#include <stride/models/cart_pole.hpp>
#include <stride/models/contact_force_edges.hpp>
#include <stride/models/hanging_chain.hpp>
#include <stride/models/jerk_point_mass.hpp>
#include <stride/models/point_mass_3d.hpp>
#include <stride/models/point_mass_acceleration_3d.hpp>
#include <stride/integrators/erk.hpp>
#include <stride/transcription/multiple_shooting.hpp>
#include <stride/solvers/sqp/sqp_solver.hpp>
#include "model_samples.hpp"

namespace stride::models {
namespace {

// ---------------------------------------------------------------------------------------------
// The four model functions as one shape, f(x, u, p, out), for the generic checks below.

struct Dynamics {
  template <class M>
  static constexpr int size = M::nx;
  template <class M, class T>
  static void eval(const M& m, const T* x, const T* u, const T* p, T* out) {
    m.dynamics(x, u, p, out);
  }
};
struct StageResidual {
  template <class M>
  static constexpr int size = M::nr;
  template <class M, class T>
  static void eval(const M& m, const T* x, const T* u, const T* p, T* out) {
    m.stage_residual(x, u, p, out);
  }
};
struct TerminalResidual {
  template <class M>
  static constexpr int size = M::nr_terminal;
  template <class M, class T>
  static void eval(const M& m, const T* x, const T*, const T* p, T* out) {
    m.terminal_residual(x, p, out);
  }
};
struct PathConstraints {
  template <class M>
  static constexpr int size = M::nh;
  template <class M, class T>
  static void eval(const M& m, const T* x, const T* u, const T* p, T* out) {
    m.path_constraints(x, u, p, out);
  }
};

// The inputs of a point as one vector z = (x, u, p).
template <class M>
std::vector<double> stacked(const Point<M>& pt) {
  std::vector<double> z(pt.x.begin(), pt.x.end());
  z.insert(z.end(), pt.u.begin(), pt.u.end());
  z.insert(z.end(), pt.p.begin(), pt.p.end());
  return z;
}

template <class F, class M, class T>
std::vector<T> evaluate(const M& model, const std::vector<T>& z, std::vector<T> out) {
  F::eval(model, z.data(), z.data() + M::nx, z.data() + M::nx + M::nu, out.data());
  return out;
}

template <class F, class M>
std::vector<double> evaluate_double(const M& model, const std::vector<double>& z) {
  return evaluate<F>(model, z, std::vector<double>(static_cast<std::size_t>(F::template size<M>)));
}

// Dual<n> derivative of every output w.r.t. every input against a central difference of the
// double evaluation; returns the largest error relative to max(1, |derivative|).
template <class F, class M>
double dual_vs_finite_difference(const M& model, const Point<M>& pt) {
  constexpr int n = M::nx + M::nu + M::np;
  constexpr int nout = F::template size<M>;
  using D = codegen::Dual<n>;
  const std::vector<double> z = stacked(pt);
  std::vector<D> zd;
  for (int j = 0; j < n; ++j) zd.push_back(D::variable(z[static_cast<std::size_t>(j)], j));
  const std::vector<D> yd = evaluate<F>(model, zd, std::vector<D>(nout));
  const std::vector<double> y = evaluate_double<F>(model, z);

  constexpr double h = 1e-6;
  double worst = 0.0;
  for (int j = 0; j < n; ++j) {
    std::vector<double> plus = z, minus = z;
    plus[static_cast<std::size_t>(j)] += h;
    minus[static_cast<std::size_t>(j)] -= h;
    const std::vector<double> yp = evaluate_double<F>(model, plus);
    const std::vector<double> ym = evaluate_double<F>(model, minus);
    for (std::size_t i = 0; i < static_cast<std::size_t>(nout); ++i) {
      EXPECT_EQ(yd[i].v, y[i]) << M::name << " output " << i;
      const double fd = (yp[i] - ym[i]) / (2 * h);
      const double d = yd[i].d[static_cast<std::size_t>(j)];
      worst = std::max(worst, std::fabs(d - fd) / std::max(1.0, std::fabs(d)));
    }
  }
  return worst;
}

// Traces with Sym: every output must be assigned, and the graph, evaluated node by node,
// must reproduce the double evaluation; returns the largest relative difference.
template <class F, class M>
double trace_vs_double(const M& model, const Point<M>& pt) {
  using codegen::Sym;
  constexpr int n = M::nx + M::nu + M::np;
  constexpr int nout = F::template size<M>;
  const std::vector<double> z = stacked(pt);
  codegen::Graph graph;
  std::vector<Sym> outputs;
  {
    codegen::TraceScope scope(graph);
    std::vector<Sym> inputs;
    for (int j = 0; j < n; ++j) inputs.push_back(Sym::node(graph.input(0, j)));
    outputs = evaluate<F>(model, inputs, std::vector<Sym>(nout, Sym::unassigned()));
  }
  std::vector<double> value(graph.size());
  for (std::size_t id = 0; id < graph.size(); ++id) {
    const codegen::Node& node = graph.node(static_cast<codegen::NodeId>(id));
    auto arg = [&](codegen::NodeId a) { return a >= 0 ? value[static_cast<std::size_t>(a)] : 0.0; };
    if (node.op == codegen::Op::Constant)
      value[id] = node.value;
    else if (node.op == codegen::Op::Input)
      value[id] = z[static_cast<std::size_t>(node.b)];
    else
      value[id] = codegen::evaluate_op(node.op, arg(node.a), arg(node.b), arg(node.c));
  }
  const std::vector<double> y = evaluate_double<F>(model, z);
  double worst = 0.0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(nout); ++i) {
    EXPECT_FALSE(outputs[i].is_unassigned()) << M::name << ": output " << i << " never assigned";
    if (outputs[i].is_unassigned()) continue;
    const double traced = value[static_cast<std::size_t>(outputs[i].id())];
    worst = std::max(worst, std::fabs(traced - y[i]) / std::max(1.0, std::fabs(y[i])));
  }
  return worst;
}

template <class M>
void check_all_functions(const M& model) {
  std::mt19937 rng(12345);
  double dual_error = 0.0, trace_error = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    const Point<M> pt = random_point(model, rng);
    dual_error = std::max({dual_error, dual_vs_finite_difference<Dynamics>(model, pt),
                           dual_vs_finite_difference<StageResidual>(model, pt),
                           dual_vs_finite_difference<TerminalResidual>(model, pt),
                           dual_vs_finite_difference<PathConstraints>(model, pt)});
    trace_error = std::max({trace_error, trace_vs_double<Dynamics>(model, pt),
                            trace_vs_double<StageResidual>(model, pt),
                            trace_vs_double<TerminalResidual>(model, pt),
                            trace_vs_double<PathConstraints>(model, pt)});
  }
  EXPECT_LT(dual_error, 1e-6) << M::name << ": Dual derivative vs central difference";
  EXPECT_LT(trace_error, 1e-13) << M::name << ": Sym trace vs double";
}

TEST(Models, DualMatchesFiniteDifferencesAndTraceMatchesDouble) {
  check_all_functions(JerkPointMass{});
  check_all_functions(PointMass3d{});
  check_all_functions(ContactForceEdges{});
  check_all_functions(ContactForceEdges2{});
  check_all_functions(MultiParticle{});
  check_all_functions(MultiParticle2{});
  check_all_functions(PointMassAcceleration3d{});
  check_all_functions(CartPole{});
  check_all_functions(HangingChain<1>{});
  check_all_functions(HangingChain<3>{});
  check_all_functions(HangingChain<8>{});
}

// ---------------------------------------------------------------------------------------------
// JerkPointMass

TEST(JerkPointMass, IsATripleIntegratorPerAxis) {
  const JerkPointMass model;
  std::mt19937 rng(1);
  for (int trial = 0; trial < 10; ++trial) {
    const Point<JerkPointMass> pt = random_point(model, rng);
    double xdot[6];
    model.dynamics(pt.x.data(), pt.u.data(), pt.p.data(), xdot);
    for (int axis = 0; axis < 2; ++axis) {
      const int i = 3 * axis;
      EXPECT_EQ(xdot[i], pt.x[i + 1]);
      EXPECT_EQ(xdot[i + 1], pt.x[i + 2]);
      EXPECT_EQ(xdot[i + 2], pt.u[axis]);
    }
  }
}

// One RK4 step with constant jerk is exact on a triple integrator, so it must give Ā, B̄ (2.38).
TEST(JerkPointMass, Rk4StepReproducesDiscreteDynamics238) {
  const JerkPointMass model;
  std::mt19937 rng(2);
  const Point<JerkPointMass> pt = random_point(model, rng);
  const double T = 0.1;
  auto f = [&](const std::array<double, 6>& x) {
    std::array<double, 6> xdot;
    model.dynamics(x.data(), pt.u.data(), pt.p.data(), xdot.data());
    return xdot;
  };
  auto axpy = [](const std::array<double, 6>& x, double a, const std::array<double, 6>& k) {
    std::array<double, 6> y;
    for (int i = 0; i < 6; ++i) y[i] = x[i] + a * k[i];
    return y;
  };
  const auto k1 = f(pt.x), k2 = f(axpy(pt.x, T / 2, k1)), k3 = f(axpy(pt.x, T / 2, k2)),
             k4 = f(axpy(pt.x, T, k3));
  for (int axis = 0; axis < 2; ++axis) {
    const int i = 3 * axis;
    const double c = pt.x[i], v = pt.x[i + 1], a = pt.x[i + 2], jerk = pt.u[axis];
    const double expected[3] = {c + T * v + T * T / 2 * a + T * T * T / 6 * jerk,
                                v + T * a + T * T / 2 * jerk, a + T * jerk};
    for (int r = 0; r < 3; ++r) {
      const double rk4 =
          pt.x[i + r] + T / 6 * (k1[i + r] + 2 * k2[i + r] + 2 * k3[i + r] + k4[i + r]);
      EXPECT_NEAR(rk4, expected[r], 1e-14);
    }
  }
}

TEST(JerkPointMass, ResidualsConstraintsAndBounds) {
  const JerkPointMass model;
  const double x[6] = {0.1, 0.3, 2.0, -0.2, -0.1, -1.0};
  const double u[2] = {5.0, -7.0};
  const double p[4] = {0.25, 0.05, 0.12, -0.1};
  const double hg = 0.814 / 9.81;
  const double zx = 0.1 - hg * 2.0, zy = -0.2 + hg * 1.0;  // z = c − (h/g) c̈
  double r[6], h[2], rt[2];
  model.stage_residual(x, u, p, r);
  model.path_constraints(x, u, p, h);
  model.terminal_residual(x, p, rt);
  EXPECT_DOUBLE_EQ(r[0], 0.3 - 0.25);
  EXPECT_DOUBLE_EQ(r[1], -0.1 - 0.05);
  EXPECT_EQ(r[2], 5.0);
  EXPECT_EQ(r[3], -7.0);
  EXPECT_DOUBLE_EQ(r[4], zx - 0.12);
  EXPECT_DOUBLE_EQ(r[5], zy + 0.1);
  EXPECT_EQ(h[0], r[4]);
  EXPECT_EQ(h[1], r[5]);
  EXPECT_EQ(rt[0], r[0]);
  EXPECT_EQ(rt[1], r[1]);

  const auto b = model.bounds();
  EXPECT_DOUBLE_EQ(b.h_upper[0], 0.1086 - 0.03);
  EXPECT_DOUBLE_EQ(b.h_upper[1], 0.069 - 0.03);
  EXPECT_EQ(b.h_lower[0], -b.h_upper[0]);
  EXPECT_EQ(b.h_lower[1], -b.h_upper[1]);
  for (double v : b.x_lower) EXPECT_EQ(v, -ocp::kInfinity);
  for (double v : b.u_upper) EXPECT_EQ(v, ocp::kInfinity);
  EXPECT_EQ(model.stage_weights(), (std::array<double, 6>{1, 1, 1e-6, 1e-6, 1e-6, 1e-6}));
  EXPECT_EQ(model.terminal_weights(), (std::array<double, 2>{1, 1}));
}

// ---------------------------------------------------------------------------------------------
// PointMass3d

// Forces bilinear in the corners put the CoP at any point of the sole; with Σf = m g and the CoP
// under the CoM, the CoM does not accelerate.
TEST(PointMass3d, WeightOverTheCopGivesZeroAcceleration) {
  const PointMass3d model;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const double a = uniform(rng, -1, 1), b = uniform(rng, -1, 1);  // CoP in half-sole units
    const double foot[3] = {uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5),
                            uniform(rng, 0.0, 0.1)};
    double x[6] = {foot[0] + a * 0.10,  foot[1] + b * 0.05,  foot[2] + uniform(rng, 0.8, 1.0),
                   uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
    const double p[8] = {foot[0], foot[1], foot[2], 0, 0, 0, 0, 0};
    double u[4];
    for (int k = 0; k < 4; ++k) {
      const auto& s = PointMass3d::kCornerSigns[static_cast<std::size_t>(k)];
      u[k] = model.mass * model.gravity * (1 + s[0] * a) * (1 + s[1] * b) / 4;
      EXPECT_GE(u[k], 0.0);
    }
    double xdot[6];
    model.dynamics(x, u, p, xdot);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(xdot[i], x[3 + i]);
    for (int i = 3; i < 6; ++i) EXPECT_NEAR(xdot[i], 0.0, 1e-12) << "axis " << i - 3;
  }
}

// m (c̈^z + g) = Σf and m c̈^x (c^z − p_c^z) = Σf (c^x − z^x), z the CoP (4.26).
TEST(PointMass3d, CopRelationOnRandomInputs) {
  const PointMass3d model;
  std::mt19937 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const Point<PointMass3d> pt = random_point(model, rng);
    double xdot[6];
    model.dynamics(pt.x.data(), pt.u.data(), pt.p.data(), xdot);
    double sum = 0, moment[2] = {0, 0};
    for (int k = 0; k < 4; ++k) {
      sum += pt.u[k];
      for (int axis = 0; axis < 2; ++axis)
        moment[axis] += model.corner(pt.p.data(), k, axis) * pt.u[k];
    }
    const double m = model.mass, g = model.gravity, height = pt.x[2] - pt.p[2];
    EXPECT_NEAR(m * (xdot[5] + g), sum, 1e-10 * sum);
    for (int axis = 0; axis < 2; ++axis) {
      const double cop = moment[axis] / sum;
      EXPECT_NEAR(m * xdot[3 + axis] * height, sum * (pt.x[axis] - cop), 1e-10 * sum);
    }
  }
}

TEST(PointMass3d, CornersResidualsAndBounds) {
  const PointMass3d model;
  double p[8] = {0.3, -0.1, 0.04, 0.0, 10, 20, 30, 40};  // walking: at_rest = 0
  EXPECT_DOUBLE_EQ(model.corner(p, 0, 0), 0.4);  // front-left
  EXPECT_DOUBLE_EQ(model.corner(p, 0, 1), -0.05);
  EXPECT_DOUBLE_EQ(model.corner(p, 2, 0), 0.2);  // rear-right
  EXPECT_DOUBLE_EQ(model.corner(p, 2, 1), -0.15);

  // Standing straight above the foot: leg length and terminal residual vanish while walking;
  // a horizon that ends standing also asks the velocity to vanish.
  const double x[6] = {0.3, -0.1, 1.04, 0.5, 0, 0};
  const double u[4] = {11, 22, 33, 44};
  double r[8], rt[6];
  model.stage_residual(x, u, p, r);
  model.terminal_residual(x, p, rt);
  EXPECT_NEAR(r[0], 0.0, 1e-15);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(r[1 + k], u[k] - p[4 + k]);
  for (double v : rt) EXPECT_NEAR(v, 0.0, 1e-15);
  p[PointMass3d::at_rest_parameter] = 1.0;
  model.terminal_residual(x, p, rt);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(rt[i], 0.0, 1e-15);
  EXPECT_EQ(rt[3], 0.5);
  EXPECT_EQ(rt[4], 0.0);
  EXPECT_EQ(rt[5], 0.0);
  const double x_leaning[6] = {0.9, 0.7, 0.04, 0, 0, 0};  // ‖c − p‖ = 1 horizontally
  model.stage_residual(x_leaning, u, p, r);
  EXPECT_NEAR(r[0], 0.0, 1e-15);

  const auto b = model.bounds();
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(b.u_lower[static_cast<std::size_t>(k)], 0.0);
    EXPECT_DOUBLE_EQ(b.u_upper[static_cast<std::size_t>(k)], 2 * 50 * 9.81);
  }
  EXPECT_EQ(model.stage_weights(), (std::array<double, 8>{1, 1e-8, 1e-8, 1e-8, 1e-8, 0, 0, 0}));
  EXPECT_EQ(model.terminal_weights(), (std::array<double, 6>{1e3, 1e3, 1e3, 1e3, 1e3, 1e3}));
}

// The SLIP term (4.43): zero on the spring-mass motion (4.42) as printed; the gravity-
// compensated target leaves exactly g⃗ there. In both models the residual is the term's at the
// model's own acceleration, and β weighs it.
TEST(SlipTerm, VanishesOnTheSpringMassMotion) {
  std::mt19937 rng(10);
  for (int trial = 0; trial < 10; ++trial) {
    const double c[3] = {uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2), uniform(rng, 0.7, 1.1)};
    const double foot[3] = {uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2), uniform(rng, 0, 0.1)};
    SlipTerm slip;
    const double m = 50, g = 9.81, l0 = 1.0;
    const Eigen::Vector3d d(c[0] - foot[0], c[1] - foot[1], c[2] - foot[2]);
    const Eigen::Vector3d spring_mass =
        slip.stiffness / m * (l0 / d.norm() - 1) * d + Eigen::Vector3d(0, 0, -g);  // (4.42)
    double r[3];
    slip.residual(c, spring_mass.data(), foot, m, g, l0, r);
    for (double v : r) EXPECT_NEAR(v, 0.0, 1e-12);
    slip.target = SlipTarget::GravityCompensated;
    slip.residual(c, spring_mass.data(), foot, m, g, l0, r);
    EXPECT_NEAR(r[0], 0.0, 1e-12);
    EXPECT_NEAR(r[1], 0.0, 1e-12);
    EXPECT_NEAR(r[2], -g, 1e-12);
  }
  PointMass3d vertical;
  vertical.slip.weight = 4e-2;
  ContactForceEdges edges;
  edges.slip.weight = 4e-2;
  EXPECT_EQ(vertical.stage_weights()[5], 4e-2);
  EXPECT_EQ(edges.stage_weights()[ContactForceEdges::nr - 1], 4e-2);
  const Point<PointMass3d> pt = random_point(vertical, rng);
  double r[PointMass3d::nr], xdot[6], expected[3];
  vertical.stage_residual(pt.x.data(), pt.u.data(), pt.p.data(), r);
  vertical.dynamics(pt.x.data(), pt.u.data(), pt.p.data(), xdot);
  vertical.slip.residual(pt.x.data(), xdot + 3, pt.p.data(), vertical.mass, vertical.gravity, vertical.leg_length, expected);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r[5 + i], expected[i]);
}

// ---------------------------------------------------------------------------------------------
// CartPole

const double* const kNoParameters = nullptr;  // np = 0

TEST(CartPole, HangingAndUprightAreEquilibria) {
  const CartPole model;
  for (double theta : {std::numbers::pi, 0.0}) {
    const double x[4] = {0.7, theta, 0, 0}, u[1] = {0};
    double xdot[4];
    model.dynamics(x, u, kNoParameters, xdot);
    for (double v : xdot) EXPECT_NEAR(v, 0.0, 1e-14) << "theta = " << theta;  // sin(π) ≈ 1e-16
  }
  // Upright is unstable: a small tilt accelerates the pole further away.
  const double x[4] = {0, 1e-3, 0, 0}, u[1] = {0};
  double xdot[4];
  model.dynamics(x, u, kNoParameters, xdot);
  EXPECT_GT(xdot[3], 0.0);
}

// The force is the only external power: dE/dt = ∇E · f(x, u) = F v for every state.
TEST(CartPole, EnergyRateIsForceTimesVelocity) {
  const CartPole model;
  const double M = model.cart_mass, m = model.pole_mass, l = model.pole_length, g = model.gravity;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Point<CartPole> pt = random_point(model, rng);
    const double s = std::sin(pt.x[1]), c = std::cos(pt.x[1]), v = pt.x[2], w = pt.x[3];
    const double grad[4] = {0, m * l * s * v * w - m * g * l * s, (M + m) * v - m * l * c * w,
                            -m * l * c * v + m * l * l * w};
    double xdot[4];
    model.dynamics(pt.x.data(), pt.u.data(), kNoParameters, xdot);
    double rate = 0;
    for (int i = 0; i < 4; ++i) rate += grad[i] * xdot[i];
    EXPECT_NEAR(rate, pt.u[0] * v, 1e-12 * (1 + std::fabs(pt.u[0] * v)));
    // and the energy() helper has that gradient
    const double h = 1e-6;
    for (int i = 0; i < 4; ++i) {
      std::array<double, 4> plus = pt.x, minus = pt.x;
      plus[static_cast<std::size_t>(i)] += h;
      minus[static_cast<std::size_t>(i)] -= h;
      EXPECT_NEAR((model.energy(plus.data()) - model.energy(minus.data())) / (2 * h), grad[i],
                  1e-7);
    }
  }
}

TEST(CartPole, ResidualsWeightsAndBounds) {
  const CartPole model;
  const double x[4] = {1, 2, 3, 4}, u[1] = {5};
  double r[5], rt[4];
  model.stage_residual(x, u, kNoParameters, r);
  model.terminal_residual(x, kNoParameters, rt);
  EXPECT_EQ((std::array<double, 5>{r[0], r[1], r[2], r[3], r[4]}),
            (std::array<double, 5>{1, 2, 3, 4, 5}));
  EXPECT_EQ((std::array<double, 4>{rt[0], rt[1], rt[2], rt[3]}),
            (std::array<double, 4>{1, 2, 3, 4}));
  EXPECT_EQ(model.stage_weights(), (std::array<double, 5>{2e3, 2e3, 2e-2, 2e-2, 2e-2}));
  EXPECT_EQ(model.terminal_weights(), (std::array<double, 4>{2e3, 2e3, 2e-2, 2e-2}));
  const auto b = model.bounds();
  EXPECT_EQ(b.u_lower[0], -80.0);
  EXPECT_EQ(b.u_upper[0], 80.0);
}

// ---------------------------------------------------------------------------------------------
// HangingChain

static_assert(HangingChain<1>::name == "hanging_chain_1");
static_assert(HangingChain<3>::name == "hanging_chain_3");
static_assert(HangingChain<8>::name == "hanging_chain_8");
static_assert(HangingChain<3>::nx == 18 && HangingChain<3>::np == 18 && HangingChain<3>::nr == 21 &&
              HangingChain<3>::nr_terminal == 18);

// x_ref is the chain's rest shape, so at x_ref with zero velocity and u = 0 nothing moves.
// Positions of points 1..3 copied from /work/shared/data/chain_acados.json, points."3".x_ref
// (7 significant digits; the residual acceleration measured there is 5.3e-6 m/s²).
TEST(HangingChain, RestShapeOfThreeMassesIsAnEquilibrium) {
  const HangingChain<3> model;
  const double positions[3][3] = {{0.3322328, -1.221933e-19, -0.2503833},
                                  {0.6704168, -2.465754e-19, -0.1798694},
                                  {0.9977296, -3.669591e-19, 0.2033002}};
  std::array<double, 18> x{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) x[static_cast<std::size_t>(6 * i + j)] = positions[i][j];
  const double u[3] = {0, 0, 0};
  double xdot[18];
  model.dynamics(x.data(), u, x.data(), xdot);
  for (int i = 0; i < 18; ++i) EXPECT_NEAR(xdot[i], 0.0, 1e-5) << "xdot[" << i << "]";
}

TEST(HangingChain, SingleMassIsTheActuatedPoint) {
  const HangingChain<1> model;
  std::mt19937 rng(6);
  const Point<HangingChain<1>> pt = random_point(model, rng);
  double xdot[6];
  model.dynamics(pt.x.data(), pt.u.data(), pt.p.data(), xdot);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(xdot[j], pt.x[3 + j]);
    EXPECT_EQ(xdot[3 + j], pt.u[j]);
  }
}

// Newton's third law: the springs' internal forces cancel, so the free masses' momentum
// changes by the pull of the first spring (at the fixed point), the last spring and gravity.
TEST(HangingChain, SpringForcesAreInternal) {
  const HangingChain<4> model;
  std::mt19937 rng(7);
  const Point<HangingChain<4>> pt = random_point(model, rng);
  double xdot[24];
  model.dynamics(pt.x.data(), pt.u.data(), pt.p.data(), xdot);
  auto spring = [&](int i, int j) {  // F_i, component j; p_0 = origin
    double d[3], len = 0;
    for (int k = 0; k < 3; ++k) {
      d[k] = pt.x[6 * (i - 1) + k] - (i == 1 ? 0.0 : pt.x[6 * (i - 2) + k]);
      len += d[k] * d[k];
    }
    return model.spring_stiffness * (1 - model.rest_length / std::sqrt(len)) * d[j];
  };
  for (int j = 0; j < 3; ++j) {
    double momentum_rate = 0;
    for (int i = 0; i < 3; ++i) momentum_rate += model.mass * xdot[6 * i + 3 + j];
    const double expected = spring(4, j) - spring(1, j) - (j == 2 ? 3 * model.mass * 9.81 : 0);
    EXPECT_NEAR(momentum_rate, expected, 1e-12);
  }
}

TEST(HangingChain, ResidualsWeightsAndBounds) {
  const HangingChain<2> model;
  std::mt19937 rng(8);
  const Point<HangingChain<2>> pt = random_point(model, rng);
  double r[15], rt[12];
  model.stage_residual(pt.x.data(), pt.u.data(), pt.p.data(), r);
  model.terminal_residual(pt.x.data(), pt.p.data(), rt);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(r[i], pt.x[i] - pt.p[i]);
    EXPECT_EQ(rt[i], r[i]);
  }
  for (int j = 0; j < 3; ++j) EXPECT_EQ(r[12 + j], pt.u[j]);
  const auto w = model.stage_weights();
  for (int i = 0; i < 15; ++i) EXPECT_EQ(w[i], i < 12 ? 0.01 : 1.0);
  for (double v : model.terminal_weights()) EXPECT_EQ(v, 0.01);

  const auto b = model.bounds();
  for (int i = 0; i < 12; ++i) {
    const bool wall = i % 6 == 1;  // y position of a point
    EXPECT_EQ(b.x_lower[i], wall ? -0.01 : -ocp::kInfinity) << i;
    EXPECT_EQ(b.x_upper[i], ocp::kInfinity) << i;
  }
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(b.u_lower[j], -10.0);
    EXPECT_EQ(b.u_upper[j], 10.0);
  }
}


// ---------------------------------------------------------------------------------------------
// ContactForceEdges

// Non-negative edge coefficients give forces inside the friction pyramid (4.45), and every
// force inside it has such coefficients: the bilinear split of its normal force over the four
// edges, f^z/4 (1 ± a)(1 ± b) for f^t = μ f^z (a, b), |a|, |b| ≤ 1.
TEST(ContactForceEdges, EdgesSpanExactlyTheFrictionPyramid) {
  const ContactForceEdges model;
  const double mu = model.friction;
  std::mt19937 rng(8);
  for (int trial = 0; trial < 50; ++trial) {
    const Point<ContactForceEdges> pt = random_point(model, rng);
    for (int k = 0; k < ContactForceEdges::kCorners; ++k) {
      double f[3];
      model.corner_force(pt.u.data(), k, f);
      for (const double row : {f[0] + mu * f[2], -f[0] + mu * f[2], f[1] + mu * f[2], -f[1] + mu * f[2], f[2]})
        EXPECT_GE(row, -1e-12);  // A' f ≥ 0 (4.45)
    }
    const double a = uniform(rng, -1, 1), b = uniform(rng, -1, 1), normal = uniform(rng, 0, 500);
    std::array<double, ContactForceEdges::nu> u{};
    for (int j = 0; j < ContactForceEdges::kEdges; ++j) {
      const auto& s = ContactForceEdges::kEdgeSigns[static_cast<std::size_t>(j)];
      u[static_cast<std::size_t>(j)] = normal / 4 * (1 + s[0] * a) * (1 + s[1] * b);
      EXPECT_GE(u[static_cast<std::size_t>(j)], 0.0);
    }
    double f[3];
    model.corner_force(u.data(), 0, f);
    EXPECT_NEAR(f[0], mu * normal * a, 1e-12 * (1 + normal));
    EXPECT_NEAR(f[1], mu * normal * b, 1e-12 * (1 + normal));
    EXPECT_NEAR(f[2], normal, 1e-12 * (1 + normal));
  }
}

// The force balance (4.1), m (c̈ + g e_z) = Σ f_k, and the path constraint equal to the moment
// balance (4.12) rows 4–6 written out independently: Σ p_k × f_k − c × m (c̈ + g e_z); with two
// feet at different heights (4.23) as well.
template <class M>
void check_force_and_moment_balance() {
  const M model;
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    const Point<M> pt = random_point(model, rng);
    double xdot[6], h[3];
    model.dynamics(pt.x.data(), pt.u.data(), pt.p.data(), xdot);
    model.path_constraints(pt.x.data(), pt.u.data(), pt.p.data(), h);
    Eigen::Vector3d total = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
    for (int k = 0; k < M::kCorners; ++k) {
      Eigen::Vector3d f, p;
      model.corner_force(pt.u.data(), k, f.data());
      const int foot = k / 4;
      const double half[2] = {model.foot_length / 2, model.foot_width / 2};
      for (int axis = 0; axis < 2; ++axis)
        p(axis) = pt.p[static_cast<std::size_t>(3 * foot + axis)] +
                  M::kCornerSigns[static_cast<std::size_t>(k % 4)][static_cast<std::size_t>(axis)] * half[axis];
      p(2) = pt.p[static_cast<std::size_t>(3 * foot + 2)];
      EXPECT_EQ(p(0), model.corner(pt.p.data(), k, 0));
      total += f;
      moment += p.cross(f);
    }
    // (4.1)–(4.2) summed over the particles: Σ_i m_i (c̈_i + g e_z) = Σ f, and the moments
    // Σ_i c_i × m_i (c̈_i + g e_z) = Σ p × f when h = 0, so h is their difference.
    const Eigen::Vector3d c(pt.x[0], pt.x[1], pt.x[2]);
    Eigen::Vector3d inertial = model.waist_mass() * Eigen::Vector3d(xdot[3], xdot[4], xdot[5] + model.gravity);
    Eigen::Vector3d inertial_moment = c.cross(inertial);
    for (int l = 0; l < M::kLegs; ++l) {
      const double* leg = pt.p.data() + M::leg_parameter + 6 * l;
      const Eigen::Vector3d load = model.leg_mass * Eigen::Vector3d(leg[3], leg[4], leg[5] + model.gravity);
      inertial += load;
      inertial_moment += Eigen::Vector3d(leg[0], leg[1], leg[2]).cross(load);
    }
    EXPECT_LT((inertial - total).norm(), 1e-10 * total.norm());
    const Eigen::Vector3d balance = moment - inertial_moment;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(h[i], balance(i), 1e-9 * (1 + moment.norm())) << i;
  }
}

TEST(ContactForceEdges, ForceAndMomentBalanceOnRandomInputs) {
  check_force_and_moment_balance<ContactForceEdges>();
  check_force_and_moment_balance<ContactForceEdges2>();
  check_force_and_moment_balance<MultiParticle>();
  check_force_and_moment_balance<MultiParticle2>();
}

// §4.2.1's multi-particle model with massless legs is the one-particle model: the same dynamics,
// moment balance and costs wherever the leg particles are.
TEST(MultiParticle, MasslessLegsGiveTheOneParticleModel) {
  MultiParticle legs;
  legs.leg_mass = 0.0;
  const ContactForceEdges one;
  std::mt19937 rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    const Point<MultiParticle> pt = random_point(legs, rng);
    std::array<double, ContactForceEdges::np> p{};  // feet, at_rest, then u_prev: the legs' slots dropped
    for (int i = 0; i <= ContactForceEdges::at_rest_parameter; ++i) p[static_cast<std::size_t>(i)] = pt.p[static_cast<std::size_t>(i)];
    for (int i = 0; i < ContactForceEdges::nu; ++i)
      p[static_cast<std::size_t>(ContactForceEdges::np - ContactForceEdges::nu + i)] =
          pt.p[static_cast<std::size_t>(MultiParticle::np - MultiParticle::nu + i)];
    double a[6], b[6], ha[3], hb[3], ra[MultiParticle::nr], rb[ContactForceEdges::nr];
    legs.dynamics(pt.x.data(), pt.u.data(), pt.p.data(), a);
    one.dynamics(pt.x.data(), pt.u.data(), p.data(), b);
    legs.path_constraints(pt.x.data(), pt.u.data(), pt.p.data(), ha);
    one.path_constraints(pt.x.data(), pt.u.data(), p.data(), hb);
    legs.stage_residual(pt.x.data(), pt.u.data(), pt.p.data(), ra);
    one.stage_residual(pt.x.data(), pt.u.data(), p.data(), rb);
    for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(a[i], b[i]);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(ha[i], hb[i]);
    for (int i = 0; i < MultiParticle::nr; ++i) EXPECT_DOUBLE_EQ(ra[i], rb[i]);
  }
}

// A leg particle accelerating forward pushes the waist particle back (the ground force fixed):
// m_w c̈_w = Σf − m_l c̈_l horizontally.
TEST(MultiParticle, ALegsAccelerationReactsOnTheWaist) {
  const MultiParticle model;
  std::mt19937 rng(18);
  Point<MultiParticle> pt = random_point(model, rng);
  double still[6], swinging[6];
  for (int l = 0; l < 2; ++l)
    for (int i = 3; i < 6; ++i) pt.p[static_cast<std::size_t>(MultiParticle::leg_parameter + 6 * l + i)] = 0.0;
  model.dynamics(pt.x.data(), pt.u.data(), pt.p.data(), still);
  pt.p[static_cast<std::size_t>(MultiParticle::leg_parameter + 3)] = 4.0;  // leg 0 forward at 4 m/s²
  model.dynamics(pt.x.data(), pt.u.data(), pt.p.data(), swinging);
  EXPECT_NEAR(swinging[3] - still[3], -model.leg_mass * 4.0 / model.waist_mass(), 1e-12);
  EXPECT_DOUBLE_EQ(swinging[4], still[4]);
}

// Double support across a stair (feet 6 cm apart in height): the SQP finds controls that keep
// the moment balance (the path equality), inside the friction pyramids, and the equalities hold
// at its solution; with the rear foot's coefficients bounded to 0 it stands on the front foot.
TEST(ContactForceEdges, DoubleSupportAcrossAStairIsSolved) {
  const ContactForceEdges2 model;
  constexpr int N = 8;
  ocp::Problem<ContactForceEdges2> problem(model, N, 0.1);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(ContactForceEdges2::np);
  p.head<6>() << 0.0, 0.1, 0.0, 0.2, -0.1, 0.06;  // rear foot on the floor, front foot on the stair
  p.tail<ContactForceEdges2::nu>().setConstant(model.mass * model.gravity / ContactForceEdges2::nu);
  problem.fill_parameters(p);
  Eigen::VectorXd x0(6);
  x0 << 0.1, 0.0, 1.0, 0.2, 0.0, 0.0;  // between the feet, moving forward
  problem.set_initial_state(x0);
  for (const bool single : {false, true}) {
    SCOPED_TRACE(single ? "front foot only" : "both feet");
    if (single)
      for (int k = 0; k < N; ++k) {
        Eigen::VectorXd upper = problem.u_upper().col(k);
        upper.head<16>().setZero();  // foot 0 lifted
        problem.set_control_bounds(k, problem.u_lower().col(k), upper);
      }
    integrators::ErkOptions erk;
    erk.backend = codegen::Backend::Interpreter;
    auto nlp = transcription::make_multiple_shooting(problem, std::shared_ptr<integrators::Integrator>(integrators::make_erk(model, erk)),
                                           codegen::Backend::Interpreter);
    nlp->set_initial_guess(nlp->constant_guess(x0, p.tail<ContactForceEdges2::nu>()));
    solvers::SqpSolver sqp(*nlp);
    const solvers::NlpResult r = sqp.solve();
    ASSERT_TRUE(solvers::succeeded(r.status)) << r.message;
    double h[3], worst = 0.0, lowest = INFINITY, rear = 0.0;
    for (int k = 0; k < N; ++k) {
      const double* x = r.w.data() + nlp->x_offset(k);
      const double* u = r.w.data() + nlp->u_offset(k);
      model.path_constraints(x, u, p.data(), h);
      for (const double v : h) worst = std::max(worst, std::abs(v));
      for (int i = 0; i < ContactForceEdges2::nu; ++i) lowest = std::min(lowest, u[i]);
      for (int i = 0; i < 16; ++i) rear += u[i];
    }
    EXPECT_LT(worst, 1e-6);     // N m
    EXPECT_GE(lowest, -1e-9);   // α ≥ 0: in the pyramids
    if (single) EXPECT_LT(rear, 1e-9);
    else EXPECT_GT(rear, 1.0);  // both feet carry
  }
}

// Standing still over the foot centre on equal vertical corner forces of total m g: no
// acceleration and no torque, on a raised foot as well (a stair, (4.23)).
TEST(ContactForceEdges, StandingOverTheFootIsAnEquilibrium) {
  const ContactForceEdges model;
  for (const double height : {0.0, 0.04, 0.12}) {
    const double x[6] = {0.2, -0.1, height + model.leg_length, 0, 0, 0};
    std::array<double, ContactForceEdges::np> p{};
    p[0] = 0.2, p[1] = -0.1, p[2] = height;
    std::array<double, ContactForceEdges::nu> u;
    u.fill(model.mass * model.gravity / ContactForceEdges::nu);  // equal edges: no tangential force
    double xdot[6], h[3], r[ContactForceEdges::nr], rt[ContactForceEdges::nr_terminal];
    model.dynamics(x, u.data(), p.data(), xdot);
    model.path_constraints(x, u.data(), p.data(), h);
    model.stage_residual(x, u.data(), p.data(), r);
    model.terminal_residual(x, p.data(), rt);
    for (int i = 3; i < 6; ++i) EXPECT_NEAR(xdot[i], 0.0, 1e-12);
    for (double v : h) EXPECT_NEAR(v, 0.0, 1e-12);
    EXPECT_NEAR(r[0], 0.0, 1e-15);
    for (double v : rt) EXPECT_NEAR(v, 0.0, 1e-15);
    // A CoM off the foot's vertical under vertical forces is a torque: h ≠ 0.
    const double leaning[6] = {0.3, -0.1, height + model.leg_length, 0, 0, 0};
    model.path_constraints(leaning, u.data(), p.data(), h);
    EXPECT_NEAR(h[1], 0.1 * model.mass * model.gravity, 1e-9);  // (p − c)^z f^x − (p − c)^x f^z
  }
  const auto b = model.bounds();
  for (double v : b.u_lower) EXPECT_EQ(v, 0.0);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(b.h_lower[static_cast<std::size_t>(i)] == 0.0 && b.h_upper[static_cast<std::size_t>(i)] == 0.0);
}

// PointMassAcceleration3d (appendix D)

// The forces behind h satisfy Newton–Euler, W f̃ = C (4.47), and are the minimum-norm ones: h
// equals m A' applied to Eigen's pseudo-inverse solution, computed independently.
TEST(PointMassAcceleration3d, ConstraintsAreThePyramidRowsOfTheMinimumNormForces) {
  const PointMassAcceleration3d model;
  std::mt19937 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const Point<PointMassAcceleration3d> pt = random_point(model, rng);
    double f[12], h[PointMassAcceleration3d::nh];
    model.minimum_norm_forces(pt.x.data(), pt.u.data(), pt.p.data(), f);
    model.path_constraints(pt.x.data(), pt.u.data(), pt.p.data(), h);
    Eigen::Matrix<double, 6, 12> W;
    const Eigen::Vector3d c(pt.x[0], pt.x[1], pt.x[2]);
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector3d p;
      for (int axis = 0; axis < 3; ++axis) p(axis) = model.corner(pt.p.data(), k, axis);
      W.block<3, 3>(0, 3 * k).setIdentity();
      for (int j = 0; j < 3; ++j) W.block<3, 1>(3, 3 * k + j) = p.cross(Eigen::Vector3d::Unit(j));  // about the origin
    }
    // (4.48) with moments about the origin: C = (a', c × a'), a' = c̈ + g e_z.
    const Eigen::Vector3d a(pt.u[0], pt.u[1], pt.u[2] + model.gravity);
    Eigen::Matrix<double, 6, 1> C;
    C << a, c.cross(a);
    const Eigen::Matrix<double, 12, 1> expected = W.completeOrthogonalDecomposition().solve(C);
    const Eigen::Map<const Eigen::Matrix<double, 12, 1>> got(f);
    EXPECT_LT((W * got - C).norm(), 1e-9 * (1 + C.norm()));
    EXPECT_LT((got - expected).norm(), 1e-9 * (1 + expected.norm()));
    const double mu = model.friction;
    for (int k = 0; k < 4; ++k) {
      const double fx = expected(3 * k), fy = expected(3 * k + 1), fz = expected(3 * k + 2);
      const double rows[5] = {fx + mu * fz, -fx + mu * fz, fy + mu * fz, -fy + mu * fz, fz};  // (4.45)
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(h[5 * k + i], rows[i], 1e-9 * (1 + std::abs(fz))) << k << ' ' << i;
    }
  }
}

// Standing over the foot: each corner carries m g / 4, straight up. A CoM beyond the foot's
// edge cannot hold still (it would need a pulling corner), and accelerating away from the foot
// then becomes feasible — the LIPM's CoP condition, from the inequalities alone.
TEST(PointMassAcceleration3d, FeasibilityIsTheSupportCondition) {
  const PointMassAcceleration3d model;
  for (const double height : {0.0, 0.06}) {
    std::array<double, PointMassAcceleration3d::np> p{};
    p[0] = 0.4, p[1] = 0.1, p[2] = height;
    const double standing[6] = {0.4, 0.1, height + 1.0, 0, 0, 0}, still[3] = {0, 0, 0};
    double h[PointMassAcceleration3d::nh];
    model.path_constraints(standing, still, p.data(), h);
    const double quarter = model.gravity / 4;  // per unit mass
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(h[5 * k + 4], quarter, 1e-9);
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(h[5 * k + i], model.friction * quarter, 1e-9);
    }
    const double beyond[6] = {0.4 + 0.15, 0.1, height + 1.0, 0, 0, 0};  // 5 cm past the front edge
    model.path_constraints(beyond, still, p.data(), h);
    EXPECT_LT(*std::min_element(h, h + PointMassAcceleration3d::nh), 0.0);
    // Falling forwards with c̈^x = g (c^x − z^x) / (c^z − p^z) and the CoP z at the foot centre,
    // 0.15 g, is feasible. (With the CoP near the front edge the minimum-norm distribution
    // already breaks friction at the unloaded rear corners: (4.49) is only sufficient.)
    const double falling[3] = {0.15 * model.gravity, 0, 0};
    model.path_constraints(beyond, falling, p.data(), h);
    EXPECT_GE(*std::min_element(h, h + PointMassAcceleration3d::nh), 0.0);
  }
  const auto b = model.bounds();
  for (double v : b.h_lower) EXPECT_EQ(v, 0.0);
}
}  // namespace
}  // namespace stride::models
