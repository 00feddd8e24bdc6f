#pragma once
// The math a model may call, for every scalar stride instantiates it with (double, the
// tracing codegen::Sym, codegen::Dual), unqualified: sin(x), sqrt(x), if_else(x < y, a, b).
// Argument-dependent lookup finds the overloads of Sym and Dual; the declarations of
// stride::math serve double. Inside namespace stride they are visible already; a model in a
// namespace of its own writes `using namespace stride::math;` — without it, abs(x) of a double
// is C's int abs(int), which truncates (ocp/model_check.hpp catches such a model).
#include <cmath>
#include <type_traits>

namespace stride::math {

using std::abs;
using std::atan2;
using std::cos;
using std::exp;
using std::fabs;
using std::fmax;
using std::fmin;
using std::log;
using std::pow;
using std::sin;
using std::sqrt;
using std::tan;
using std::tanh;

/// Branch-free selection that the tracer can record: `condition ? if_true : if_false`.
/// For double (and dual numbers) the condition is a bool; for codegen::Sym it is a traced
/// comparison and an overload in codegen/sym.hpp records the selection.
template <class T>
T if_else(bool condition, const T& if_true, const std::type_identity_t<T>& if_false) {
  return condition ? if_true : if_false;
}

/// The sign of x: 1, -1 or 0 (a recorded operation for codegen::Sym, zero derivative).
inline double sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

}  // namespace stride::math

namespace stride {
using namespace math;  // stride's own models and code call the math unqualified
}  // namespace stride
