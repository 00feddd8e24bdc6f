// A stride user's program against the installed package: the user's model (in its own
// models/ folder, whose name stride also uses) solved by SQP over stride's multiple shooting,
// and a QP by stride's dense solver. Exit 0 iff both are right.
#include <cmath>
#include <cstdio>
#include <string>

#include <stride/integrators/erk.hpp>
#include <stride/models/lipm_walking.hpp>  // stride's, beside the user's file of the same name
#include <stride/ocp/model_check.hpp>
#include <stride/transcription/multiple_shooting.hpp>
#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/sqp/sqp_solver.hpp>

#include "models/lipm_walking.hpp"  // the user's

int main() {
  static_assert(user::Cart::users_own_header && stride::models::LipmWalking::nx == 8);

  // Point to point in 2 s: from rest at 0 to rest at 1, |F| ≤ 1 N.
  const user::Cart cart;
  stride::ocp::check_traced_matches_double(cart);  // throws if doubles and tracing disagree
  stride::ocp::Problem<user::Cart> problem(cart, 20, 0.1);
  problem.set_initial_state(Eigen::Vector2d(0.0, 0.0));
  stride::integrators::ErkOptions erk;
  erk.backend = stride::codegen::Backend::Interpreter;
  auto nlp = stride::transcription::make_multiple_shooting(
      problem, std::shared_ptr<stride::integrators::Integrator>(stride::integrators::make_erk(cart, erk)),
      stride::codegen::Backend::Interpreter);
  const stride::solvers::NlpResult r = stride::solvers::SqpSolver(*nlp).solve();
  const double end = r.w(nlp->x_offset(20));
  std::printf("SQP: %s in %d iterations, the cart ends at %.4f m\n", std::string(stride::solvers::to_string(r.status)).c_str(), r.iterations, end);
  if (!stride::solvers::succeeded(r.status) || std::abs(end - 1.0) > 0.05) return 1;

  // min ½‖x‖² − x₀ subject to x₀ + x₁ ≤ 0.5: x = (0.75, −0.25).
  stride::solvers::qp::QpProblem qp;
  qp.H = Eigen::Matrix2d::Identity();
  qp.g = Eigen::Vector2d(-1.0, 0.0);
  qp.A = Eigen::RowVector2d(1.0, 1.0);
  qp.lb = Eigen::Vector2d::Constant(-INFINITY);
  qp.ub = Eigen::Vector2d::Constant(INFINITY);
  qp.lbA = Eigen::VectorXd::Constant(1, -INFINITY);
  qp.ubA = Eigen::VectorXd::Constant(1, 0.5);
  stride::solvers::qp::DenseQpSolver solver(2, 1);
  const stride::solvers::qp::QpResult& q = solver.solve(qp);
  std::printf("QP: %s, x = (%.6f, %.6f)\n", stride::solvers::qp::to_string(q.status), q.x(0), q.x(1));
  return q.status == stride::solvers::qp::QpStatus::Solved && std::abs(q.x(0) - 0.75) < 1e-9 &&
                 std::abs(q.x(1) + 0.25) < 1e-9
             ? 0
             : 1;
}
