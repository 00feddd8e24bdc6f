#pragma once
// Forward-mode dual numbers with N directions: the independent check of the code generator's
// derivatives (and its speed baseline). A model's templated function evaluated with Dual<N>
// gives values and N directional derivatives in one pass; Dual<N, Dual<N>> gives second
// derivatives (Hessians).
#include <array>
#include <cstddef>
#include <type_traits>
#include <cmath>

namespace stride::codegen {

template <int N, class V = double>
struct Dual {
  V v{};                  // value
  std::array<V, N> d{};   // derivatives along the N directions

  Dual() = default;
  Dual(double value) : v(value) {}                               // NOLINT: model literals
  template <class W = V, class = std::enable_if_t<!std::is_same_v<W, double>>>
  Dual(const V& value) : v(value) {}                             // NOLINT
  static Dual variable(const V& value, int direction) {
    Dual x;
    x.v = value;
    x.d[static_cast<std::size_t>(direction)] = V(1.0);
    return x;
  }

  // Chain rule: r = value, r.d = sa * a.d (+ sb * b.d).
  static Dual chain(const V& value, const V& sa, const Dual& a) {
    Dual r;
    r.v = value;
    for (std::size_t i = 0; i < N; ++i) r.d[i] = sa * a.d[i];
    return r;
  }
  static Dual chain(const V& value, const V& sa, const Dual& a, const V& sb, const Dual& b) {
    Dual r;
    r.v = value;
    for (std::size_t i = 0; i < N; ++i) r.d[i] = sa * a.d[i] + sb * b.d[i];
    return r;
  }

  Dual& operator+=(const Dual& o) { return *this = *this + o; }
  Dual& operator-=(const Dual& o) { return *this = *this - o; }
  Dual& operator*=(const Dual& o) { return *this = *this * o; }
  Dual& operator/=(const Dual& o) { return *this = *this / o; }

  friend Dual operator+(const Dual& a) { return a; }
  friend Dual operator-(const Dual& a) { return chain(-a.v, V(-1.0), a); }
  friend Dual operator+(const Dual& a, const Dual& b) { return chain(a.v + b.v, V(1.0), a, V(1.0), b); }
  friend Dual operator-(const Dual& a, const Dual& b) { return chain(a.v - b.v, V(1.0), a, V(-1.0), b); }
  friend Dual operator*(const Dual& a, const Dual& b) { return chain(a.v * b.v, b.v, a, a.v, b); }
  friend Dual operator/(const Dual& a, const Dual& b) {
    const V q = a.v / b.v;
    return chain(q, V(1.0) / b.v, a, -q / b.v, b);
  }
  friend bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
  friend bool operator<=(const Dual& a, const Dual& b) { return a.v <= b.v; }
  friend bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
  friend bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }
  friend bool operator==(const Dual& a, const Dual& b) { return a.v == b.v; }
  friend bool operator!=(const Dual& a, const Dual& b) { return a.v != b.v; }

  friend Dual sin(const Dual& a) { using std::sin, std::cos; return chain(sin(a.v), cos(a.v), a); }
  friend Dual cos(const Dual& a) { using std::sin, std::cos; return chain(cos(a.v), -sin(a.v), a); }
  friend Dual tan(const Dual& a) {
    using std::tan;
    const V t = tan(a.v);
    return chain(t, V(1.0) + t * t, a);
  }
  friend Dual exp(const Dual& a) {
    using std::exp;
    const V e = exp(a.v);
    return chain(e, e, a);
  }
  friend Dual log(const Dual& a) { using std::log; return chain(log(a.v), V(1.0) / a.v, a); }
  friend Dual sqrt(const Dual& a) {
    using std::sqrt;
    const V s = sqrt(a.v);
    return chain(s, V(0.5) / s, a);
  }
  friend Dual tanh(const Dual& a) {
    using std::tanh;
    const V t = tanh(a.v);
    return chain(t, V(1.0) - t * t, a);
  }
  friend Dual fabs(const Dual& a) {
    using std::fabs;
    return chain(fabs(a.v), V(a.v > V(0.0) ? 1.0 : (a.v < V(0.0) ? -1.0 : 0.0)), a);
  }
  friend Dual abs(const Dual& a) { return fabs(a); }
  friend Dual sign(const Dual& a) { return Dual(a.v > V(0.0) ? 1.0 : (a.v < V(0.0) ? -1.0 : 0.0)); }
  friend Dual pow(const Dual& a, const Dual& b) {
    using std::pow, std::log;
    const V p = pow(a.v, b.v);
    const V db = a.v > V(0.0) ? V(p * log(a.v)) : V(0.0);
    return chain(p, b.v * pow(a.v, b.v - V(1.0)), a, db, b);
  }
  friend Dual atan2(const Dual& y, const Dual& x) {
    using std::atan2;
    const V r2 = x.v * x.v + y.v * y.v;
    return chain(atan2(y.v, x.v), x.v / r2, y, -y.v / r2, x);
  }
  friend Dual fmin(const Dual& a, const Dual& b) { return a.v <= b.v ? a : b; }
  friend Dual fmax(const Dual& a, const Dual& b) { return a.v >= b.v ? a : b; }
};

}  // namespace stride::codegen
