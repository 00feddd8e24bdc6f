#pragma once
// The tracing scalar. A model's templated functions, instantiated with Sym, record every
// operation into the active Graph instead of computing it. A TraceScope makes a graph
// active for the current thread; Sym values are meaningful only inside it.
#include <concepts>
#include <memory>

#include <stride/codegen/graph.hpp>

namespace stride::codegen {

/// Makes `graph` the active graph of this thread for the scope's lifetime (scopes nest).
class TraceScope {
 public:
  explicit TraceScope(Graph& graph);
  ~TraceScope();
  TraceScope(const TraceScope&) = delete;
  TraceScope& operator=(const TraceScope&) = delete;

 private:
  Graph* previous_;
};

/// The active graph; throws std::logic_error outside a TraceScope.
Graph& active_graph();

class Sym {
 public:
  Sym();                 // the constant 0
  Sym(double value);     // NOLINT: implicit, so that model code can mix in literals
  static Sym node(NodeId id) { return Sym(id, Tag{}); }
  /// Markers for trace outputs that were never assigned / guard cells past an output.
  static Sym unassigned() { return Sym(kUnassigned, Tag{}); }
  static Sym guard() { return Sym(kGuard, Tag{}); }

  NodeId id() const { return id_; }
  bool is_unassigned() const { return id_ == kUnassigned; }
  bool is_guard() const { return id_ == kGuard; }

  // A branch on a traced value (`if (x[0] < 0.0)`, `a > b ? a : b`, `!x`) cannot be recorded:
  // the trace would keep one side for every input. Say what to write instead.
  template <class B>
    requires std::same_as<B, bool>
  explicit operator B() const {
    static_assert(!std::same_as<B, bool>,
                  "stride: a branch on a traced value (if, ?:, !, && or || on a codegen::Sym) "
                  "cannot be recorded; write if_else(condition, if_true, if_false), e.g. "
                  "if_else(x[0] < 0.0, -x[0], x[0]), or fmin / fmax / abs");
    return false;
  }

  Sym& operator+=(const Sym& o);
  Sym& operator-=(const Sym& o);
  Sym& operator*=(const Sym& o);
  Sym& operator/=(const Sym& o);

 private:
  struct Tag {};
  static constexpr NodeId kUnassigned = -1;
  static constexpr NodeId kGuard = -2;
  Sym(NodeId id, Tag) : id_(id) {}
  NodeId id_;
};

Sym operator-(const Sym& a);
Sym operator+(const Sym& a);
Sym operator+(const Sym& a, const Sym& b);
Sym operator-(const Sym& a, const Sym& b);
Sym operator*(const Sym& a, const Sym& b);
Sym operator/(const Sym& a, const Sym& b);
// Comparisons record a condition node (1 or 0) for if_else; a Sym never converts to bool.
Sym operator<(const Sym& a, const Sym& b);
Sym operator<=(const Sym& a, const Sym& b);
Sym operator>(const Sym& a, const Sym& b);
Sym operator>=(const Sym& a, const Sym& b);
Sym operator==(const Sym& a, const Sym& b);
Sym operator!=(const Sym& a, const Sym& b);

Sym sin(const Sym& a);
Sym cos(const Sym& a);
Sym tan(const Sym& a);
Sym exp(const Sym& a);
Sym log(const Sym& a);
Sym sqrt(const Sym& a);
Sym tanh(const Sym& a);
Sym fabs(const Sym& a);
Sym abs(const Sym& a);
Sym sign(const Sym& a);
Sym pow(const Sym& a, const Sym& b);
Sym atan2(const Sym& y, const Sym& x);
Sym fmin(const Sym& a, const Sym& b);
Sym fmax(const Sym& a, const Sym& b);
Sym if_else(const Sym& condition, const Sym& if_true, const Sym& if_false);

}  // namespace stride::codegen
