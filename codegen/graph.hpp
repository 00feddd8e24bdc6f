#pragma once
// The expression graph: a hash-consed DAG of scalar operations. Every node is created
// through Graph, which folds constants, applies algebraic identities (x + 0, x * 1, x * 0,
// x - x, --x, ...) and returns the existing node when an identical one exists, so common
// subexpressions are merged as they are recorded. Node ids are topologically ordered: the
// operands of a node always have smaller ids.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace stride::codegen {

using NodeId = std::int32_t;

enum class Op : std::uint8_t {
  Constant,  // value
  Input,     // element b of input a
  // unary
  Neg, Sin, Cos, Tan, Exp, Log, Sqrt, Tanh, Fabs, Sign,
  // binary
  Add, Sub, Mul, Div, Pow, Atan2, Fmin, Fmax, Lt, Le, Eq, Ne,
  // ternary
  IfElse,  // a != 0 ? b : c
  // Fused operations of the interpreter tape and the C emitter only, never graph nodes.
  MulAdd,   // a * b + c
  MulSub,   // a * b - c
  MulRsub,  // c - a * b
  Return,   // end of a tape
};

int arity(Op op);
const char* op_name(Op op);
bool is_commutative(Op op);

struct Node {
  Op op = Op::Constant;
  NodeId a = -1, b = -1, c = -1;
  double value = 0.0;  // the constant of a Constant node
  bool operator==(const Node& other) const;
};

class Graph {
 public:
  NodeId constant(double value);
  NodeId input(int input_index, int element);
  NodeId unary(Op op, NodeId a);
  NodeId binary(Op op, NodeId a, NodeId b);
  NodeId if_else(NodeId condition, NodeId if_true, NodeId if_false);
  /// Any operation by arity; dispatches to unary/binary/if_else.
  NodeId apply(Op op, NodeId a, NodeId b = -1, NodeId c = -1);

  const Node& node(NodeId id) const { return nodes_[static_cast<std::size_t>(id)]; }
  std::size_t size() const { return nodes_.size(); }
  bool is_constant(NodeId id) const { return node(id).op == Op::Constant; }
  bool is_constant(NodeId id, double value) const {
    return is_constant(id) && node(id).value == value;
  }
  NodeId zero() { return constant(0.0); }
  NodeId one() { return constant(1.0); }

  /// How many times intern() found an existing node: a measure of merged subexpressions.
  std::size_t merged_count() const { return merged_; }

 private:
  struct NodeHash {
    std::size_t operator()(const Node& n) const;
  };
  NodeId intern(Node node);
  void check_operand(NodeId id) const;

  std::vector<Node> nodes_;
  std::unordered_map<Node, NodeId, NodeHash> index_;
  std::size_t merged_ = 0;
};

/// Evaluates one operation on doubles; the single definition of every op's meaning, shared
/// by constant folding, the interpreter and (by construction) the C emitter's tests.
double evaluate_op(Op op, double a, double b, double c);

}  // namespace stride::codegen
