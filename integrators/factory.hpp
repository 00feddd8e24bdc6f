#pragma once
// Integrators by name, as scenario files and the command line select them:
// "erk", "cvodes" or "exact-lti" (the last only for models that declare themselves LTI).
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include <stride/integrators/continuous_dynamics.hpp>
#include <stride/integrators/cvodes.hpp>
#include <stride/integrators/erk.hpp>
#include <stride/integrators/exact_lti.hpp>

namespace stride::integrators {

struct IntegratorOptions {
  ErkOptions erk;
  CvodesOptions cvodes;
  /// How CVODES evaluates the model's dynamics and Jacobian.
  codegen::Backend cvodes_backend = codegen::Backend::Jit;
};

inline constexpr std::string_view kIntegratorNames = "erk, cvodes, exact-lti";

template <ocp::Model M>
std::unique_ptr<Integrator> make_integrator(std::string_view method, const M& model,
                                            const IntegratorOptions& options = {}) {
  if (method == "erk") return make_erk(model, options.erk);
  if (method == "cvodes")
    return std::make_unique<Cvodes>(ContinuousDynamics::of(model, options.cvodes_backend), options.cvodes);
  if (method == "exact-lti") {
    if constexpr (LinearTimeInvariant<M>) {
      return make_exact_lti(model);
    } else {
      throw std::invalid_argument("integrator exact-lti needs a linear time-invariant model; " +
                                  std::string(M::name) + " does not declare linear_time_invariant");
    }
  }
  throw std::invalid_argument("unknown integrator '" + std::string(method) + "'; known: " +
                              std::string(kIntegratorNames));
}

}  // namespace stride::integrators
