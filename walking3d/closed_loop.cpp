#include <stride/walking3d/closed_loop.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

#include <stride/integrators/factory.hpp>
#include <stride/models/contact_force_edges.hpp>
#include <stride/models/point_mass_3d.hpp>
#include <stride/models/point_mass_acceleration_3d.hpp>
#include <stride/transcription/multiple_shooting.hpp>
#include <stride/solvers/mpc_controller.hpp>
#include <stride/walking3d/leg_particles.hpp>

namespace stride::walking3d {

namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

template <class M>
M make_model(const Scenario3d& s) {
  M m;
  m.mass = s.robot.mass;
  m.gravity = s.robot.gravity;
  m.leg_length = s.robot.leg_length;
  m.foot_length = s.robot.foot_length;
  m.foot_width = s.robot.foot_width;
  m.leg_length_weight = s.weights.leg_length;
  m.force_rate_weight = s.weights.force_rate;
  m.terminal_weight = s.weights.terminal;
  m.slip = s.slip;
  m.slip.weight = s.weights.slip;
  if constexpr (!std::is_same_v<M, models::PointMass3d>) {
    m.friction = s.robot.friction;
  }
  if constexpr (!std::is_same_v<M, models::PointMassAcceleration3d>) {
    m.max_force_factor = s.robot.max_force_factor;
  }
  if constexpr (std::is_same_v<M, models::MultiParticle>) {
    m.leg_mass = s.robot.leg_mass;
  }
  return m;
}

// The normal forces of the four corners [N] for the controls u at state x.
template <class M>
std::array<double, 4> corner_normal_forces(const M& model, const double* x, const double* u, const double* p) {
  std::array<double, 4> normal;
  if constexpr (std::is_same_v<M, models::PointMassAcceleration3d>) {
    double f[12];  // per unit mass
    model.minimum_norm_forces(x, u, p, f);
    for (std::size_t k = 0; k < 4; ++k) normal[k] = model.mass * f[3 * k + 2];
  } else if constexpr (std::is_same_v<M, models::ContactForceEdges> || std::is_same_v<M, models::MultiParticle>) {
    for (int k = 0; k < 4; ++k) {
      double f[3];
      model.corner_force(u, k, f);
      normal[static_cast<std::size_t>(k)] = f[2];
    }
  } else {
    for (std::size_t k = 0; k < 4; ++k) normal[k] = u[k];
  }
  return normal;
}

// The controls of standing still: the weight shared equally (no acceleration).
template <class M>
Eigen::VectorXd standing_controls(const M& model) {
  if constexpr (std::is_same_v<M, models::PointMassAcceleration3d>) return Eigen::VectorXd::Zero(M::nu);
  return Eigen::VectorXd::Constant(M::nu, model.mass * model.gravity / M::nu);
}

// Stage parameters p = (foot centre, at_rest, [leg particles at time t,] u_prev), the layout of
// the 3D models.
template <class M>
void fill_parameters(const Scenario3d& s, double t, const Vector3d& foot, bool at_rest, const double* u_prev,
                     VectorXd& p) {
  p.head<3>() = foot;
  p(M::at_rest_parameter) = at_rest ? 1.0 : 0.0;
  if constexpr (std::is_same_v<M, models::MultiParticle>) {
    const std::array<LegParticle, 2> legs = leg_particles(s, t);
    for (int l = 0; l < 2; ++l) {
      p.segment<3>(M::leg_parameter + 6 * l) = legs[static_cast<std::size_t>(l)].position;
      p.segment<3>(M::leg_parameter + 6 * l + 3) = legs[static_cast<std::size_t>(l)].acceleration;
    }
  }
  p.tail<M::nu>() = Eigen::Map<const Eigen::Matrix<double, M::nu, 1>>(u_prev);
}

// The ground reaction force Σ f [N]: the particles' m (c̈ + g e_z) summed.
template <class M>
Vector3d ground_reaction(const M& model, const double* u, const Vector3d& acceleration) {
  if constexpr (std::is_same_v<M, models::MultiParticle>) {
    Vector3d f;
    model.total_force(u, f.data());
    return f;
  } else {
    return model.mass * (acceleration + Vector3d(0, 0, model.gravity));
  }
}

template <class M>
RunResult3d run(const Scenario3d& s, const RunOptions& options) {
  const M model = make_model<M>(s);
  constexpr int nx = M::nx;
  const int N = s.horizon;
  const double T = s.sample_time;

  ocp::Problem<M> problem(model, N, T);
  const VectorXd u_stand = standing_controls(model);
  VectorXd p(M::np);
  fill_parameters<M>(s, 0.0, s.footstep(0), false, u_stand.data(), p);
  problem.fill_parameters(p);
  VectorXd x(nx);
  x << s.initial_com, s.initial_velocity;
  problem.set_initial_state(x);

  integrators::IntegratorOptions io;
  io.erk.substeps = s.solver.erk_substeps;
  io.erk.backend = options.backend;
  io.cvodes_backend = options.backend;
  auto nlp = transcription::make_multiple_shooting(
      problem, std::shared_ptr<integrators::Integrator>(integrators::make_integrator(s.solver.integrator, model, io)),
      options.backend);
  // Ipopt with an integrator without second derivatives (CVODES): the Gauss-Newton Hessian
  // rather than limited-memory BFGS, which needed thousands of iterations per sample.
  if (s.solver.solver == solvers::MpcSolver::Ipopt && !nlp->integrator().has_hessian())
    nlp->set_nlp_hessian(ocp::HessianKind::GaussNewton);
  integrators::ErkOptions plant_options;
  plant_options.backend = options.backend;
  const auto plant = integrators::make_erk(model, plant_options);

  solvers::MpcControllerOptions co;
  co.solver = s.solver.solver;
  co.iterations = s.solver.iterations;
  co.ipopt = s.solver.ipopt;
  if (s.solver.max_iterations > 0) {
    co.sqp.max_iterations = s.solver.max_iterations;
    if (!co.ipopt.find("max_iter")) co.ipopt.set("max_iter", s.solver.max_iterations);
  }
  solvers::MpcController controller(*nlp, co);

  RunResult3d result;
  VectorXd plan = nlp->constant_guess(x, u_stand);  // the previous plan, for u_prev of each stage
  VectorXd u_applied = u_stand;

  // The horizon of sample j: support foot per stage, the previous plan's forces for (4.36),
  // and whether it ends standing on the last footstep, past the walk's sampled time (the
  // terminal rest of models/leg_costs.hpp).
  const int walked_samples = s.gait.steps * s.samples_per_step();
  auto set_horizon = [&](int j) {
    for (int k = 0; k <= N; ++k) {
      const double* u_prev = k == 0 ? u_applied.data() : plan.data() + nlp->u_offset(std::min(k, N - 1));
      const bool ends_standing = k == N && j + N >= walked_samples;
      fill_parameters<M>(s, (j + k) * T, s.footstep(s.support_of_sample(j + k)), ends_standing, u_prev, p);
      nlp->set_parameters(k, p);
    }
  };

  // Every solver starts from the solution of the first problem by SQP to convergence (if it
  // converges; else from standing still), whose forces are also the first u_prev of (4.36).
  set_horizon(0);
  nlp->set_initial_guess(plan);
  const solvers::NlpResult first = solvers::SqpSolver(*nlp).solve();
  if (solvers::succeeded(first.status)) {
    plan = first.w;
    set_horizon(0);  // u_prev of stages k ≥ 1 from the converged plan
  }
  controller.initialize(plan);

  const int samples = s.total_samples();
  const int substeps = s.plant_substeps;
  const double dt = T / substeps;
  VectorXd xdot(nx), next(nx);
  auto end = [&](const std::string& status, const std::string& message, double t) {
    result.end_status = status;
    result.message = message;
    result.end_time = t;
  };
  for (int j = 0; j < samples; ++j) {
    const double t0 = j * T;
    if (j > 0) set_horizon(j);
    const VectorXd& u = controller.sample(x);
    const solvers::MpcSample& sample = controller.last_sample();
    ++result.samples;
    ++result.status_counts[std::string(solvers::to_string(sample.status))];
    result.solve_us.push_back(sample.solve_us);
    result.solve_cpu_us.push_back(sample.cpu_us);
    if (sample.failed && result.failed_samples++ == 0) {
      result.first_failure_time = t0;
      result.first_failure = sample.message;
    }
    if (controller.consecutive_failures() >= N) {
      end("solver_failed", "the solver failed " + std::to_string(controller.consecutive_failures()) +
                               " samples in a row (a plan of " + std::to_string(N) +
                               " stages bridges " + std::to_string(N - 1) + "); last: " + sample.message,
          t0);
      return result;
    }
    u_applied = u;
    plan = controller.plan();
    const int support = s.support_of_sample(j);
    const Vector3d foot = s.footstep(support);
    for (int i = 0; i < substeps; ++i) {
      TrajectoryRow row;
      row.t = t0 + i * dt;
      fill_parameters<M>(s, row.t, foot, false, u_applied.data(), p);
      row.support = support;
      row.com = x.head<3>();
      row.velocity = x.tail<3>();
      model.dynamics(x.data(), u.data(), p.data(), xdot.data());
      row.acceleration = xdot.tail<3>();
      row.grf = ground_reaction(model, u.data(), row.acceleration);
      row.foot = foot;
      double sum = 0.0;
      Eigen::Vector2d moment = Eigen::Vector2d::Zero();
      row.min_contact_force = INFINITY;
      row.corner_normal_forces = corner_normal_forces(model, x.data(), u.data(), p.data());
      for (int k = 0; k < 4; ++k) {
        const double f = row.corner_normal_forces[static_cast<std::size_t>(k)];
        sum += f;
        moment += f * Eigen::Vector2d(model.corner(p.data(), k, 0), model.corner(p.data(), k, 1));
        row.min_contact_force = std::min(row.min_contact_force, f);
      }
      row.cop = sum > 0 ? Eigen::Vector2d(moment / sum) : foot.head<2>();
      row.leg_length = (row.com - foot).norm();
      row.solve_us = sample.solve_us;
      row.iterations = sample.iterations;
      result.rows.push_back(row);
      if (options.on_row) options.on_row(row);
      try {
        plant->integrate(j, dt, x.data(), u.data(), p.data(), next.data());
      } catch (const std::exception& e) {
        end("integration_failed", std::string("the plant's integration failed: ") + e.what(), row.t);
        return result;
      }
      x = next;
      const double leg = (x.head<3>() - foot).norm();
      if (!x.allFinite()) {
        end("integration_failed", "the plant's state is not finite at t = " + std::to_string(row.t + dt) + " s",
            row.t + dt);
        return result;
      }
      if (!(x(2) > foot.z())) {
        end("fell", "the CoM fell to the support surface of footstep " + std::to_string(support) + " at t = " +
                        std::to_string(row.t + dt) + " s",
            row.t + dt);
        return result;
      }
      if (!(leg <= s.robot.max_leg_length)) {
        end("fell", "the CoM left the leg's reach at t = " + std::to_string(row.t + dt) + " s: " +
                        std::to_string(leg) + " m from footstep " + std::to_string(support) +
                        " (robot.max_leg_length " + std::to_string(s.robot.max_leg_length) + " m)",
            row.t + dt);
        return result;
      }
    }
  }
  result.end_time = samples * T;
  return result;
}

}  // namespace

RunResult3d simulate_3d(const Scenario3d& scenario, const RunOptions& options) {
  Scenario3d s = scenario;
  fill_defaults(s);
  validate(s);
  switch (s.model) {
    case ContactModel::VerticalForces: return run<models::PointMass3d>(s, options);
    case ContactModel::ForceEdges: return run<models::ContactForceEdges>(s, options);
    case ContactModel::Accelerations: return run<models::PointMassAcceleration3d>(s, options);
    case ContactModel::MultiParticle: return run<models::MultiParticle>(s, options);
  }
  throw std::logic_error("simulate_3d: unknown contact model");
}

}  // namespace stride::walking3d
