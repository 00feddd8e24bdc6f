#include <stride/integrators/integrator.hpp>

#include <cmath>

namespace stride::integrators {

IntegrationError::IntegrationError(int stage, const std::string& message)
    : std::runtime_error("stage " + std::to_string(stage) + ": " + message), stage_(stage) {}

namespace {

// The first non-finite entry of v[n], or -1.
int first_non_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return i;
  return -1;
}

std::string value_text(double v) { return std::isnan(v) ? "NaN" : (v > 0 ? "inf" : "-inf"); }

}  // namespace

void Integrator::hessian(int stage, double h, const double* x, const double* u, const double* p,
                         const double* mu, double* H) {
  if (!has_hessian())
    throw std::logic_error(std::string(name()) + " on " + model_name_ + " provides no second derivatives");
  check_inputs(stage, h, x, u, p);
  if (const int i = first_non_finite(mu, nx_); i >= 0)
    throw IntegrationError(stage, std::string(name()) + " on " + model_name_ + ": multiplier mu[" +
                                      std::to_string(i) + "] is " + value_text(mu[i]));
  step_hessian(stage, h, x, u, p, mu, H);
  const int nz = nx_ + nu_;
  if (const int i = first_non_finite(H, nz * nz); i >= 0)
    throw IntegrationError(stage, std::string(name()) + " on " + model_name_ + ": Hessian entry " +
                                      std::to_string(i) + " is " + value_text(H[i]));
}

void Integrator::step_hessian(int, double, const double*, const double*, const double*,
                              const double*, double*) {
  throw std::logic_error(std::string(name()) + " provides no second derivatives");
}

void Integrator::check_inputs(int stage, double h, const double* x, const double* u,
                              const double* p) const {
  // Built only on an error path: the checks themselves allocate nothing.
  auto who = [this] { return std::string(name()) + " on " + model_name_; };
  if (!std::isfinite(h) || h <= 0)
    throw IntegrationError(stage, who() + ": step h = " + std::to_string(h) + " must be positive and finite");
  const struct {
    const char* label;
    const double* v;
    int n;
  } inputs[] = {{"x", x, nx_}, {"u", u, nu_}, {"p", p, np_}};
  for (const auto& in : inputs)
    if (const int i = first_non_finite(in.v, in.n); i >= 0)
      throw IntegrationError(stage, who() + ": input " + in.label + "[" + std::to_string(i) + "] is " + value_text(in.v[i]));
}

void Integrator::integrate(int stage, double h, const double* x, const double* u, const double* p,
                           double* x_next, const Sensitivities* sensitivities) {
  check_inputs(stage, h, x, u, p);
  auto who = [this] { return std::string(name()) + " on " + model_name_; };
  step(stage, h, x, u, p, x_next, sensitivities);
  if (const int i = first_non_finite(x_next, nx_); i >= 0)
    throw IntegrationError(stage, who() + ": the state became non-finite (x_next[" + std::to_string(i) + "] = " +
                                      value_text(x_next[i]) + "); the model's dynamics returned NaN or inf");
  if (sensitivities) {
    const struct {
      const char* label;
      const double* m;
      int n;
    } outs[] = {{"A", sensitivities->A, nx_ * nx_}, {"B", sensitivities->B, nx_ * nu_}, {"P", sensitivities->P, nx_ * np_}};
    for (const auto& o : outs)
      if (o.m)
        if (const int i = first_non_finite(o.m, o.n); i >= 0)
          throw IntegrationError(stage, who() + ": sensitivity " + o.label + " entry " + std::to_string(i) + " is " + value_text(o.m[i]));
  }
}

}  // namespace stride::integrators
