// After the first stage, integrating a horizon allocates nothing (STYLE.md: no allocation in a
// solver's per-sample loop). Counts every C++ heap allocation of this test binary; SUNDIALS
// allocates with malloc, which this does not see (checked once by hand with an LD_PRELOAD
// malloc counter: zero calls after construction).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "integrators/factory.hpp"
#include "model_samples.hpp"
#include "models/standard_problems.hpp"
#include "solvers/sqp/real_time_iteration.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// GCC cannot see that these pair with the malloc above.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace stride::integrators {
namespace {

template <class M>
long allocations_over_a_horizon(const M& model, const char* method) {
  IntegratorOptions options;
  options.erk.substeps = 2;
  auto integrator = make_integrator(method, model, options);
  std::mt19937 rng(3);
  const auto pt = models::random_point(model, rng);
  std::vector<double> next(M::nx), A(M::nx * M::nx), B(M::nx * M::nu), P(M::nx * M::np);
  const Sensitivities s{A.data(), B.data(), P.data()};
  integrator->integrate(0, 0.1, pt.x.data(), pt.u.data(), pt.p.data(), next.data(), &s);  // warm-up
  const long before = g_allocations.load();
  for (int stage = 1; stage <= 20; ++stage) {
    integrator->integrate(stage, 0.1, pt.x.data(), pt.u.data(), pt.p.data(), next.data(), &s);
    integrator->integrate(stage, 0.1, pt.x.data(), pt.u.data(), pt.p.data(), next.data());
  }
  return g_allocations.load() - before;
}

TEST(Allocations, NonePerStageAfterTheFirst) {
  EXPECT_EQ(allocations_over_a_horizon(models::PointMass3d{}, "erk"), 0);
  EXPECT_EQ(allocations_over_a_horizon(models::PointMass3d{}, "cvodes"), 0);
  EXPECT_EQ(allocations_over_a_horizon(models::HangingChain<3>{}, "cvodes"), 0);
  EXPECT_EQ(allocations_over_a_horizon(models::JerkPointMass{}, "exact-lti"), 0);
}

// A closed-loop RTI sample (prepare + feedback + plant) allocates nothing once the loop runs:
// the chain with its wall constraints becoming active and inactive along the way.
TEST(Allocations, NonePerRealTimeIterationSample) {
  models::StandardProblemOptions o;
  o.backend = codegen::Backend::Interpreter;
  models::StandardProblem p = models::make_standard_problem("hanging_chain_2", o);
  solvers::RealTimeIteration rti(*p.nlp);
  Eigen::VectorXd x = p.nlp->initial_state(), next = x;
  const Eigen::VectorXd parameters = p.nlp->problem().parameters.col(0);
  const auto sample = [&](int k) {
    rti.prepare();
    const Eigen::VectorXd& u = rti.feedback(x);
    p.plant->integrate(k, p.sample_time, x.data(), u.data(), parameters.data(), next.data());
    x = next;
  };
  for (int k = 0; k < 3; ++k) sample(k);  // warm-up: the first QP sizes the solver
  const long before = g_allocations.load();
  for (int k = 3; k < 60; ++k) sample(k);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(rti.last_sample().status, solvers::SolveStatus::Solved);
}

TEST(Allocations, TheCounterSeesAllocations) {
  const long before = g_allocations.load();
  std::vector<double> v(static_cast<std::size_t>(100 + ::testing::UnitTest::GetInstance()->random_seed()));
  v[5] = 1.0;
  EXPECT_GE(g_allocations.load() - before, 1);
  EXPECT_EQ(v[5], 1.0);
}

}  // namespace
}  // namespace stride::integrators
