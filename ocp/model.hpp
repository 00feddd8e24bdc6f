#pragma once
// The OCP model concept. A model is a plain struct: compile-time dimensions and templated
// member functions, with no symbolic type in sight. stride instantiates the functions with
// double (simulation), codegen::Sym (tracing into an expression graph for code generation)
// and codegen::Dual (derivative checks). Example: models/cart_pole.hpp.
//
//   struct MyModel {
//     static constexpr std::string_view name = "my_model";
//     static constexpr int nx = 2, nu = 1, np = 0;   // states, controls, stage parameters
//     static constexpr int nr = 3, nr_terminal = 2;   // least-squares residuals
//     static constexpr int nh = 0;                    // general path constraints
//     template <class T> void dynamics(const T* x, const T* u, const T* p, T* xdot) const;
//     template <class T> void stage_residual(const T* x, const T* u, const T* p, T* r) const;
//     template <class T> void terminal_residual(const T* x, const T* p, T* r) const;
//     template <class T> void path_constraints(const T* x, const T* u, const T* p, T* h) const;
//     ocp::Bounds<nx, nu, nh> bounds() const;                 // simple bounds, bounds of h
//     std::array<double, nr> stage_weights() const;           // cost ½ Σ w_i r_i²
//     std::array<double, nr_terminal> terminal_weights() const;
//   };
//
// The continuous dynamics are ẋ = f(x, u, p). The stage cost is ½ Σᵢ wᵢ rᵢ(x, u, p)², the
// terminal cost ½ Σᵢ wᵢ r_Nᵢ(x, p)² (least squares, so Gauss-Newton applies), the path
// constraints h_lower <= h(x, u, p) <= h_upper. Call math unqualified (sin, sqrt, if_else):
// see ocp/scalar_math.hpp.
#include <array>
#include <concepts>
#include <string_view>

#include <stride/codegen/dual.hpp>
#include <stride/codegen/sym.hpp>
#include <stride/ocp/bounds.hpp>
#include <stride/ocp/scalar_math.hpp>

namespace stride::ocp {

template <class M>
concept HasDimensions = requires {
  { M::name } -> std::convertible_to<std::string_view>;
  { M::nx } -> std::convertible_to<int>;
  { M::nu } -> std::convertible_to<int>;
  { M::np } -> std::convertible_to<int>;
  { M::nr } -> std::convertible_to<int>;
  { M::nr_terminal } -> std::convertible_to<int>;
  { M::nh } -> std::convertible_to<int>;
};

// Each function must accept double, the tracing scalar and dual numbers, i.e. be a template.
using CheckDual = codegen::Dual<1>;
template <class M>
concept HasDynamics = requires(const M& m, const double* a, double* out, const codegen::Sym* s,
                               codegen::Sym* sout, const CheckDual* d, CheckDual* dout) {
  m.dynamics(a, a, a, out);
  m.dynamics(s, s, s, sout);
  m.dynamics(d, d, d, dout);
};

template <class M>
concept HasStageResidual = requires(const M& m, const double* a, double* out, const codegen::Sym* s,
                                    codegen::Sym* sout, const CheckDual* d, CheckDual* dout) {
  m.stage_residual(a, a, a, out);
  m.stage_residual(s, s, s, sout);
  m.stage_residual(d, d, d, dout);
};

template <class M>
concept HasTerminalResidual = requires(const M& m, const double* a, double* out,
                                       const codegen::Sym* s, codegen::Sym* sout,
                                       const CheckDual* d, CheckDual* dout) {
  m.terminal_residual(a, a, out);
  m.terminal_residual(s, s, sout);
  m.terminal_residual(d, d, dout);
};

template <class M>
concept HasPathConstraints = requires(const M& m, const double* a, double* out,
                                      const codegen::Sym* s, codegen::Sym* sout, const CheckDual* d,
                                      CheckDual* dout) {
  m.path_constraints(a, a, a, out);
  m.path_constraints(s, s, s, sout);
  m.path_constraints(d, d, d, dout);
};

template <class M>
concept HasBounds = requires(const M& m) {
  { m.bounds() } -> std::convertible_to<Bounds<M::nx, M::nu, M::nh>>;
};

template <class M>
concept HasWeights = requires(const M& m) {
  { m.stage_weights() } -> std::convertible_to<std::array<double, M::nr>>;
  { m.terminal_weights() } -> std::convertible_to<std::array<double, M::nr_terminal>>;
};

template <class M>
concept Model = HasDimensions<M> && HasDynamics<M> && HasStageResidual<M> &&
    HasTerminalResidual<M> && HasPathConstraints<M> && HasBounds<M> && HasWeights<M>;

/// Checks a model at compile time, with a message naming the first thing that is missing.
/// Use as `static_assert(ocp::check_model<MyModel>());`; every stride entry point that takes
/// a model does so.
template <class M>
consteval bool check_model() {
  static_assert(HasDimensions<M>,
                "stride model: needs `static constexpr std::string_view name` and "
                "`static constexpr int nx, nu, np, nr, nr_terminal, nh`");
  if constexpr (HasDimensions<M>) {
    static_assert(
        M::nx > 0 && M::nu >= 0 && M::np >= 0 && M::nr >= 0 && M::nr_terminal >= 0 && M::nh >= 0,
        "stride model: nx must be positive and nu, np, nr, nr_terminal, nh non-negative");
    static_assert(HasDynamics<M>,
                  "stride model: missing `template <class T> void dynamics(const T* x, const T* u, "
                  "const T* p, T* xdot) const`");
    static_assert(HasStageResidual<M>,
                  "stride model: missing `template <class T> void stage_residual(const T* x, "
                  "const T* u, const T* p, T* r) const`");
    static_assert(HasTerminalResidual<M>,
                  "stride model: missing `template <class T> void terminal_residual(const T* x, "
                  "const T* p, T* r) const`");
    static_assert(HasPathConstraints<M>,
                  "stride model: missing `template <class T> void path_constraints(const T* x, "
                  "const T* u, const T* p, T* h) const` (an empty body when nh == 0)");
    static_assert(HasBounds<M>, "stride model: missing `ocp::Bounds<nx, nu, nh> bounds() const`");
    static_assert(HasWeights<M>,
                  "stride model: missing `std::array<double, nr> stage_weights() const` or "
                  "`std::array<double, nr_terminal> terminal_weights() const`");
  }
  return Model<M>;
}

}  // namespace stride::ocp
