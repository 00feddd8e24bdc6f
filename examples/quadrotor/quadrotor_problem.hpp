#pragma once
// The quadrotor's point-to-point OCP, as a catalogue problem (catalogue/standard_problems.hpp):
// from hovering at the origin to the target (1, 1) m, N = 40 stages of 0.05 s, RK4 with 2
// steps per stage; the closed-loop plant is RK4 with 10 steps per sample.
#include <memory>

#include <Eigen/Core>

#include <stride/catalogue/standard_problems.hpp>
#include <stride/integrators/factory.hpp>
#include <stride/transcription/multiple_shooting.hpp>

#include "quadrotor.hpp"

namespace example {

inline const Eigen::Vector2d kTarget(1.0, 1.0);
inline constexpr int kStages = 40;
inline constexpr double kSampleTime = 0.05;

inline stride::catalogue::StandardProblem make_quadrotor_problem(const stride::catalogue::StandardProblemOptions& options) {
  using namespace stride;
  const Quadrotor model;
  ocp::Problem<Quadrotor> problem(model, kStages, kSampleTime);
  problem.set_initial_state(Eigen::VectorXd::Zero(Quadrotor::nx));
  problem.fill_parameters(kTarget);
  integrators::IntegratorOptions io;
  io.erk.table = integrators::ButcherTable::rk4();
  io.erk.substeps = 2;
  io.erk.backend = options.backend;
  io.cvodes_backend = options.backend;
  catalogue::StandardProblem p;
  p.sample_time = kSampleTime;
  p.nlp = transcription::make_multiple_shooting(
      problem, std::shared_ptr<integrators::Integrator>(integrators::make_integrator(options.integrator, model, io)),
      options.backend);
  // Start from hovering in place: u = hover thrust, x = 0.
  p.nlp->set_initial_guess(p.nlp->constant_guess(Eigen::VectorXd::Zero(Quadrotor::nx),
                                                 Eigen::VectorXd::Constant(Quadrotor::nu, model.hover_thrust())));
  io.erk.substeps = 10;
  p.plant = integrators::make_integrator("erk", model, io);
  return p;
}

}  // namespace example
