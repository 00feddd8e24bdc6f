#include <stride/bench/walking_qp_sequence.hpp>

#include <stdexcept>
#include <string>

#include <stride/integrators/exact_lti.hpp>

namespace stride::bench {

namespace {
constexpr double kT = 0.1, kHeightOverG = 0.814 / 9.81;  // sample time [s], h/g [s²]
}  // namespace

std::vector<solvers::qp::QpProblem> walking_qp_sequence(int N, int samples) {
  using solvers::qp::QpProblem;
  // One axis: state (c, ċ, c̈), control the jerk; exact (2.38) and the predictions (2.40)–(2.46).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  A(0, 1) = A(1, 2) = 1.0;
  const integrators::ZeroOrderHold zoh = integrators::zero_order_hold(A, Eigen::Vector3d(0, 0, 1), kT);
  const auto cop = integrators::lti_prediction(zoh, Eigen::RowVector3d(1, 0, -kHeightOverG), N);
  const auto vel = integrators::lti_prediction(zoh, Eigen::RowVector3d(0, 1, 0), N);
  const double alpha = 1e-6, beta = 1e-2;  // jerk and CoP-centring weights
  const Eigen::MatrixXd Hc =
      alpha * Eigen::MatrixXd::Identity(N, N) + beta * cop.U.transpose() * cop.U + vel.U.transpose() * vel.U;

  const int n = 2 * N, m = 4 * N + 8;
  std::vector<QpProblem> qps;
  Eigen::Vector3d state[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  solvers::qp::DenseQpSolver solver(n, m);
  for (int i = 0; i < samples; ++i) {
    QpProblem qp;
    qp.H = Eigen::MatrixXd::Zero(n, n);
    qp.g = Eigen::VectorXd::Zero(n);
    qp.A = Eigen::MatrixXd::Zero(m, n);
    qp.lbA.resize(m);
    qp.ubA.resize(m);
    qp.lb = Eigen::VectorXd::Constant(n, -50.0);  // jerk bounds [m/s³]
    qp.ub = Eigen::VectorXd::Constant(n, 50.0);
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::VectorXd v_ref = Eigen::VectorXd::Constant(N, axis == 0 ? 0.3 : 0.0);
      // CoP reference: centred for the first 8 samples, then steps of 8 samples (0.8 s) of
      // 0.24 m forward (0.3 m/s), alternating ±0.1 m laterally.
      Eigen::VectorXd foot(N);
      for (int k = 0; k < N; ++k) {
        const int step = (i + k + 1) / 8;
        foot(k) = axis == 0 ? 0.24 * step : (step == 0 ? 0.0 : (step % 2 ? 0.1 : -0.1));
      }
      const Eigen::VectorXd z_free = cop.S * state[axis], v_free = vel.S * state[axis];
      qp.H.block(axis * N, axis * N, N, N) = Hc;
      qp.g.segment(axis * N, N) = beta * cop.U.transpose() * (z_free - foot) + vel.U.transpose() * (v_free - v_ref);
      const double half = axis == 0 ? 0.07 : 0.04;  // CoP within ±half of the foot
      qp.A.block(axis * 2 * N, axis * N, N, N) = cop.U;
      qp.lbA.segment(axis * 2 * N, N) = foot - z_free - Eigen::VectorXd::Constant(N, half);
      qp.ubA.segment(axis * 2 * N, N) = foot - z_free + Eigen::VectorXd::Constant(N, half);
      qp.A.block(axis * 2 * N + N, axis * N, N, N) = vel.U;  // |velocity| ≤ 0.5
      qp.lbA.segment(axis * 2 * N + N, N) = -Eigen::VectorXd::Constant(N, 0.5) - v_free;
      qp.ubA.segment(axis * 2 * N + N, N) = Eigen::VectorXd::Constant(N, 0.5) - v_free;
    }
    for (int r = 0; r < 8; ++r) {  // |jerk_x + jerk_y| bounded early on
      qp.A(4 * N + r, r) = qp.A(4 * N + r, N + r) = 1.0;
      qp.lbA(4 * N + r) = -60.0;
      qp.ubA(4 * N + r) = 60.0;
    }
    const solvers::qp::QpResult& r = solver.solve(qp);
    if (r.status != solvers::qp::QpStatus::Solved)
      throw std::runtime_error("walking QP sequence (N = " + std::to_string(N) + "), sample " + std::to_string(i) + ": " +
                               solvers::qp::to_string(r.status) + ": " + r.message);
    for (int axis = 0; axis < 2; ++axis) state[axis] = zoh.A * state[axis] + zoh.B * r.x(axis * N);
    qps.push_back(std::move(qp));
  }
  return qps;
}

}  // namespace stride::bench
