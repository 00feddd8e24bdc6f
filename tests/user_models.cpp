// Models as a user writes them, in namespaces of their own; this file includes nothing but
// stride's headers, as a user's would (see user_models.hpp).
#include "user_models.hpp"

#include <array>
#include <string_view>

#include <stride/ocp/model_check.hpp>

// The same model twice, in namespaces of a user's: y' = |x| u − min(x, 0.5).
#define STRIDE_TEST_ABS_MODEL                                                                 \
  struct AbsModel {                                                                           \
    static constexpr std::string_view name = "user_abs";                                      \
    static constexpr int nx = 1, nu = 1, np = 0, nr = 2, nr_terminal = 1, nh = 1;             \
    template <class T>                                                                        \
    void dynamics(const T* x, const T* u, const T*, T* xdot) const {                          \
      xdot[0] = abs(x[0]) * u[0] - fmin(x[0], T(0.5));                                        \
    }                                                                                         \
    template <class T>                                                                        \
    void stage_residual(const T* x, const T* u, const T*, T* r) const {                       \
      r[0] = abs(x[0] - 0.25);                                                                \
      r[1] = u[0];                                                                            \
    }                                                                                         \
    template <class T>                                                                        \
    void terminal_residual(const T* x, const T*, T* r) const { r[0] = x[0]; }                 \
    template <class T>                                                                        \
    void path_constraints(const T* x, const T* u, const T*, T* h) const {                     \
      h[0] = if_else(x[0] < u[0], x[0], u[0]);                                                \
    }                                                                                         \
    stride::ocp::Bounds<nx, nu, nh> bounds() const { return {}; }                             \
    std::array<double, nr> stage_weights() const { return {1.0, 1.0}; }                       \
    std::array<double, nr_terminal> terminal_weights() const { return {1.0}; }                \
  };

namespace user_with_math {
using namespace stride::math;
STRIDE_TEST_ABS_MODEL
}  // namespace user_with_math

namespace user_without_math {
using stride::math::fmin;  // all but abs: the mistake of a user who took only what they saw fail
using stride::math::if_else;
STRIDE_TEST_ABS_MODEL
inline double abs_of(double x) { return abs(x); }
}  // namespace user_without_math

namespace user_models {

double truncating_abs_of(double x) { return user_without_math::abs_of(x); }
void check_abs_model_without_math() { stride::ocp::check_traced_matches_double(user_without_math::AbsModel{}); }
void check_abs_model_with_math() { stride::ocp::check_traced_matches_double(user_with_math::AbsModel{}); }

}  // namespace user_models
