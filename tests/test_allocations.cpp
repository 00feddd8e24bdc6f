// After the first stage, integrating a horizon allocates nothing, and neither does a QP solve
// after the first (STYLE.md: no allocation in a solver's per-sample loop). Counts every C++
// heap allocation of this test binary; SUNDIALS allocates with malloc, which this does not see
// (checked once by hand with an LD_PRELOAD malloc counter: zero calls after construction).
// Eigen's temporaries are malloc'ed too: the sanitizer build (EIGEN_RUNTIME_NO_MALLOC) makes
// Eigen assert on any heap allocation inside the measured loops.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <vector>

#include <stride/integrators/factory.hpp>
#include "model_samples.hpp"
#include <stride/catalogue/standard_problems.hpp>
#include "random_qp.hpp"
#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/qp/soft_constraints.hpp>
#include <stride/solvers/sqp/real_time_iteration.hpp>

namespace {
std::atomic<long> g_allocations{0};

// While alive, an Eigen heap allocation is an assertion failure (builds with
// EIGEN_RUNTIME_NO_MALLOC; elsewhere it does nothing).
struct EigenHeapForbidden {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  EigenHeapForbidden() { Eigen::internal::set_is_malloc_allowed(false); }
  ~EigenHeapForbidden() { Eigen::internal::set_is_malloc_allowed(true); }
#else
  EigenHeapForbidden() {}  // user-provided: no unused-variable warning
#endif
  EigenHeapForbidden(const EigenHeapForbidden&) = delete;
  EigenHeapForbidden& operator=(const EigenHeapForbidden&) = delete;
};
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
  const EigenHeapForbidden no_eigen_heap;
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
// the chain with its wall constraints becoming active and inactive along the way (NMF 1: the
// cost's matrices repeat, so the condensing updates only its vectors).
class AllocationsPerRtiSample : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(Chains, AllocationsPerRtiSample, ::testing::Values("hanging_chain_1", "hanging_chain_2"));

TEST_P(AllocationsPerRtiSample, NoneOnceTheLoopRuns) {
  catalogue::StandardProblemOptions o;
  o.backend = codegen::Backend::Interpreter;
  catalogue::StandardProblem p = catalogue::make_standard_problem(GetParam(), o);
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
  {
    const EigenHeapForbidden no_eigen_heap;
    for (int k = 3; k < 60; ++k) sample(k);
  }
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

namespace stride::solvers::qp {
namespace {

// After a first solve, the dense QP solver allocates nothing: cold and warm solves, new H and A
// each time (refactorisation, new transformed normals), and softened solves with slacks released;
// small and large (n = 160: Eigen's blocked triangular solve would take heap workspace).
class AllocationsPerQpSolve : public ::testing::TestWithParam<std::pair<int, int>> {};
INSTANTIATE_TEST_SUITE_P(Sizes, AllocationsPerQpSolve,
                         ::testing::Values(std::pair<int, int>{20, 40}, std::pair<int, int>{160, 200}));

TEST_P(AllocationsPerQpSolve, NoneAfterTheFirst) {
  const auto [n, m] = GetParam();
  std::mt19937 rng(5);
  std::vector<QpProblem> qps;
  for (int i = 0; i < 12; ++i) qps.push_back(stride::testing::random_qp(rng, n, m, {0.05, 0.2, i % 3 ? 0 : 2}));
  QpProblem infeasible = qps[0];  // rows 0 and 1 contradict: x₀ ≥ 1 and x₀ ≤ 0
  infeasible.A.topRows(2).setZero();
  infeasible.A(0, 0) = infeasible.A(1, 0) = 1.0;
  infeasible.lbA(0) = 1.0;
  infeasible.ubA(0) = std::numeric_limits<double>::infinity();
  infeasible.lbA(1) = -std::numeric_limits<double>::infinity();
  infeasible.ubA(1) = 0.0;
  infeasible.lb(0) = -std::numeric_limits<double>::infinity();
  infeasible.ub(0) = std::numeric_limits<double>::infinity();
  DenseQpSolver solver(n, m);
  SoftConstraintQpSolver soft(n, m);
  const WorkingSet warm = solver.solve(qps[1]).working_set;  // first solves: warm-up
  const SoftWorkingSet soft_warm = soft.solve(infeasible).working_set;
  ASSERT_TRUE(soft.solve(infeasible).softened);
  const long before = g_allocations.load();
  int solved = 0;
  {
    const EigenHeapForbidden no_eigen_heap;
    for (const QpProblem& p : qps) {
      solved += solver.solve(p).status == QpStatus::Solved;
      solved += solver.solve(p, &warm).status == QpStatus::Solved;
      solved += solver.solve(p, &solver.solve(p).working_set).status == QpStatus::Solved;  // same H, A: cached path
      solved += solver.solve_same_matrices(p, &warm).status == QpStatus::Solved;
      solved += soft.solve(p).status == QpStatus::Solved;
    }
    for (int i = 0; i < 5; ++i) {
      solved += soft.solve(infeasible).status == QpStatus::Solved;
      solved += soft.solve(infeasible, &soft_warm).status == QpStatus::Solved;
    }
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(solved, 5 * 12 + 10);
}

}  // namespace
}  // namespace stride::solvers::qp
