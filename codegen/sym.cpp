#include <stride/codegen/sym.hpp>

#include <stdexcept>

namespace stride::codegen {

namespace {
thread_local Graph* g_active = nullptr;

NodeId checked(const Sym& s) {
  if (s.is_unassigned())
    throw std::logic_error("codegen: a traced value was read before it was assigned");
  if (s.is_guard())
    throw std::logic_error("codegen: a traced value past the end of an output array was read");
  return s.id();
}
Sym un(Op op, const Sym& a) { return Sym::node(active_graph().unary(op, checked(a))); }
Sym bin(Op op, const Sym& a, const Sym& b) {
  return Sym::node(active_graph().binary(op, checked(a), checked(b)));
}
}  // namespace

TraceScope::TraceScope(Graph& graph) : previous_(g_active) { g_active = &graph; }
TraceScope::~TraceScope() { g_active = previous_; }

Graph& active_graph() {
  if (!g_active)
    throw std::logic_error("codegen: a Sym was used outside a TraceScope (no active graph)");
  return *g_active;
}

Sym::Sym() : id_(active_graph().zero()) {}
Sym::Sym(double value) : id_(active_graph().constant(value)) {}

Sym& Sym::operator+=(const Sym& o) { return *this = *this + o; }
Sym& Sym::operator-=(const Sym& o) { return *this = *this - o; }
Sym& Sym::operator*=(const Sym& o) { return *this = *this * o; }
Sym& Sym::operator/=(const Sym& o) { return *this = *this / o; }

Sym operator-(const Sym& a) { return un(Op::Neg, a); }
Sym operator+(const Sym& a) { return Sym::node(checked(a)); }
Sym operator+(const Sym& a, const Sym& b) { return bin(Op::Add, a, b); }
Sym operator-(const Sym& a, const Sym& b) { return bin(Op::Sub, a, b); }
Sym operator*(const Sym& a, const Sym& b) { return bin(Op::Mul, a, b); }
Sym operator/(const Sym& a, const Sym& b) { return bin(Op::Div, a, b); }
Sym operator<(const Sym& a, const Sym& b) { return bin(Op::Lt, a, b); }
Sym operator<=(const Sym& a, const Sym& b) { return bin(Op::Le, a, b); }
Sym operator>(const Sym& a, const Sym& b) { return bin(Op::Lt, b, a); }
Sym operator>=(const Sym& a, const Sym& b) { return bin(Op::Le, b, a); }
Sym operator==(const Sym& a, const Sym& b) { return bin(Op::Eq, a, b); }
Sym operator!=(const Sym& a, const Sym& b) { return bin(Op::Ne, a, b); }

Sym sin(const Sym& a) { return un(Op::Sin, a); }
Sym cos(const Sym& a) { return un(Op::Cos, a); }
Sym tan(const Sym& a) { return un(Op::Tan, a); }
Sym exp(const Sym& a) { return un(Op::Exp, a); }
Sym log(const Sym& a) { return un(Op::Log, a); }
Sym sqrt(const Sym& a) { return un(Op::Sqrt, a); }
Sym tanh(const Sym& a) { return un(Op::Tanh, a); }
Sym fabs(const Sym& a) { return un(Op::Fabs, a); }
Sym abs(const Sym& a) { return un(Op::Fabs, a); }
Sym sign(const Sym& a) { return un(Op::Sign, a); }
Sym pow(const Sym& a, const Sym& b) { return bin(Op::Pow, a, b); }
Sym atan2(const Sym& y, const Sym& x) { return bin(Op::Atan2, y, x); }
Sym fmin(const Sym& a, const Sym& b) { return bin(Op::Fmin, a, b); }
Sym fmax(const Sym& a, const Sym& b) { return bin(Op::Fmax, a, b); }
Sym if_else(const Sym& condition, const Sym& if_true, const Sym& if_false) {
  return Sym::node(active_graph().if_else(checked(condition), checked(if_true), checked(if_false)));
}

}  // namespace stride::codegen
