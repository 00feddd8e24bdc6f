// Integrators by name: every method on the same stage gives the same map (to its accuracy),
// and bad names are clear errors.
#include <gtest/gtest.h>

#include <random>

#include <stride/integrators/factory.hpp>
#include "model_samples.hpp"

namespace stride::integrators {
namespace {

TEST(IntegratorFactory, EveryMethodIntegratesTheJerkModelAlike) {
  const models::JerkPointMass model;
  std::mt19937 rng(8);
  const auto pt = models::random_point(model, rng);
  std::array<double, 6> reference{};
  make_integrator("exact-lti", model)->integrate(0, 0.1, pt.x.data(), pt.u.data(), pt.p.data(), reference.data());
  for (const char* method : {"erk", "cvodes", "exact-lti"}) {
    IntegratorOptions options;
    options.erk.backend = codegen::Backend::Interpreter;
    options.cvodes_backend = codegen::Backend::Interpreter;
    auto integrator = make_integrator(method, model, options);
    EXPECT_EQ(integrator->name(), method);
    std::array<double, 6> next{};
    integrator->integrate(0, 0.1, pt.x.data(), pt.u.data(), pt.p.data(), next.data());
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(next[static_cast<std::size_t>(i)], reference[static_cast<std::size_t>(i)], 1e-8) << method;
  }
}

TEST(IntegratorFactory, BadNamesAreClearErrors) {
  try {
    (void)make_integrator("rk45", models::CartPole{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown integrator 'rk45'; known: erk, cvodes, exact-lti"), std::string::npos) << e.what();
  }
  try {
    (void)make_integrator("exact-lti", models::CartPole{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cart_pole does not declare linear_time_invariant"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stride::integrators
