#include <stride/codegen/graph.hpp>

#include <bit>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace stride::codegen {

int arity(Op op) {
  switch (op) {
    case Op::Constant:
    case Op::Input:
    case Op::Return: return 0;
    case Op::Neg: case Op::Sin: case Op::Cos: case Op::Tan: case Op::Exp: case Op::Log:
    case Op::Sqrt: case Op::Tanh: case Op::Fabs: case Op::Sign: return 1;
    case Op::IfElse:
    case Op::MulAdd:
    case Op::MulSub:
    case Op::MulRsub: return 3;
    default: return 2;
  }
}

const char* op_name(Op op) {
  switch (op) {
    case Op::Constant: return "constant";
    case Op::Input: return "input";
    case Op::Neg: return "neg";
    case Op::Sin: return "sin";
    case Op::Cos: return "cos";
    case Op::Tan: return "tan";
    case Op::Exp: return "exp";
    case Op::Log: return "log";
    case Op::Sqrt: return "sqrt";
    case Op::Tanh: return "tanh";
    case Op::Fabs: return "fabs";
    case Op::Sign: return "sign";
    case Op::Add: return "add";
    case Op::Sub: return "sub";
    case Op::Mul: return "mul";
    case Op::Div: return "div";
    case Op::Pow: return "pow";
    case Op::Atan2: return "atan2";
    case Op::Fmin: return "fmin";
    case Op::Fmax: return "fmax";
    case Op::Lt: return "lt";
    case Op::Le: return "le";
    case Op::Eq: return "eq";
    case Op::Ne: return "ne";
    case Op::IfElse: return "if_else";
    case Op::MulAdd: return "mul_add";
    case Op::MulSub: return "mul_sub";
    case Op::MulRsub: return "mul_rsub";
    case Op::Return: return "return";
  }
  return "?";
}

bool is_commutative(Op op) {
  return op == Op::Add || op == Op::Mul || op == Op::Fmin || op == Op::Fmax || op == Op::Eq ||
         op == Op::Ne;
}

double evaluate_op(Op op, double a, double b, double c) {
  switch (op) {
    case Op::Neg: return -a;
    case Op::Sin: return std::sin(a);
    case Op::Cos: return std::cos(a);
    case Op::Tan: return std::tan(a);
    case Op::Exp: return std::exp(a);
    case Op::Log: return std::log(a);
    case Op::Sqrt: return std::sqrt(a);
    case Op::Tanh: return std::tanh(a);
    case Op::Fabs: return std::fabs(a);
    case Op::Sign: return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0);
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::Pow: return std::pow(a, b);
    case Op::Atan2: return std::atan2(a, b);
    case Op::Fmin: return std::fmin(a, b);
    case Op::Fmax: return std::fmax(a, b);
    case Op::Lt: return a < b ? 1.0 : 0.0;
    case Op::Le: return a <= b ? 1.0 : 0.0;
    case Op::Eq: return a == b ? 1.0 : 0.0;
    case Op::Ne: return a != b ? 1.0 : 0.0;
    case Op::IfElse: return a != 0.0 ? b : c;
    case Op::MulAdd: return a * b + c;
    case Op::MulSub: return a * b - c;
    case Op::MulRsub: return c - a * b;
    case Op::Constant:
    case Op::Input:
    case Op::Return: break;
  }
  throw std::logic_error("codegen::evaluate_op: not an operation");
}

bool Node::operator==(const Node& o) const {
  // Constants compare by bit pattern so that 0.0 and -0.0 (and NaNs) stay distinct.
  return op == o.op && a == o.a && b == o.b && c == o.c &&
         std::bit_cast<std::uint64_t>(value) == std::bit_cast<std::uint64_t>(o.value);
}

std::size_t Graph::NodeHash::operator()(const Node& n) const {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  mix(static_cast<std::uint64_t>(n.op));
  mix(static_cast<std::uint32_t>(n.a));
  mix(static_cast<std::uint32_t>(n.b));
  mix(static_cast<std::uint32_t>(n.c));
  mix(std::bit_cast<std::uint64_t>(n.value));
  return static_cast<std::size_t>(h);
}

void Graph::check_operand(NodeId id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= nodes_.size())
    throw std::logic_error("codegen::Graph: operand " + std::to_string(id) +
                           " is not a node of this graph (an output read before it was "
                           "assigned, or a Sym from another trace)");
}

NodeId Graph::intern(Node node) {
  auto [it, inserted] = index_.try_emplace(node, static_cast<NodeId>(nodes_.size()));
  if (inserted)
    nodes_.push_back(node);
  else
    ++merged_;
  return it->second;
}

NodeId Graph::constant(double value) { return intern(Node{Op::Constant, -1, -1, -1, value}); }

NodeId Graph::input(int input_index, int element) {
  return intern(Node{Op::Input, input_index, element, -1, 0.0});
}

NodeId Graph::unary(Op op, NodeId a) {
  if (arity(op) != 1) throw std::logic_error(std::string("codegen: not unary: ") + op_name(op));
  check_operand(a);
  const Node& na = node(a);
  if (na.op == Op::Constant) return constant(evaluate_op(op, na.value, 0, 0));
  if (op == Op::Neg && na.op == Op::Neg) return na.a;               // --x = x
  if (op == Op::Fabs && (na.op == Op::Fabs || na.op == Op::Sqrt || na.op == Op::Exp)) return a;
  if (op == Op::Sign && na.op == Op::Sign) return a;
  return intern(Node{op, a, -1, -1, 0.0});
}

NodeId Graph::binary(Op op, NodeId a, NodeId b) {
  if (arity(op) != 2) throw std::logic_error(std::string("codegen: not binary: ") + op_name(op));
  check_operand(a);
  check_operand(b);
  const bool ca = is_constant(a), cb = is_constant(b);
  if (ca && cb) return constant(evaluate_op(op, node(a).value, node(b).value, 0));
  const double va = ca ? node(a).value : 0.0, vb = cb ? node(b).value : 0.0;
  switch (op) {
    case Op::Add:
      if (ca && va == 0) return b;
      if (cb && vb == 0) return a;
      if (node(b).op == Op::Neg) return binary(Op::Sub, a, node(b).a);  // a + (-c) = a - c
      if (node(a).op == Op::Neg) return binary(Op::Sub, b, node(a).a);
      break;
    case Op::Sub:
      if (cb && vb == 0) return a;
      if (ca && va == 0) return unary(Op::Neg, b);
      if (a == b) return zero();
      if (node(b).op == Op::Neg) return binary(Op::Add, a, node(b).a);  // a - (-c) = a + c
      break;
    case Op::Mul:
      if ((ca && va == 0) || (cb && vb == 0)) return zero();
      if (ca && va == 1) return b;
      if (cb && vb == 1) return a;
      if (ca && va == -1) return unary(Op::Neg, b);
      if (cb && vb == -1) return unary(Op::Neg, a);
      if (node(a).op == Op::Neg && node(b).op == Op::Neg) return binary(Op::Mul, node(a).a, node(b).a);
      break;
    case Op::Div:
      if (ca && va == 0) return zero();
      if (cb && vb == 1) return a;
      if (cb && vb == -1) return unary(Op::Neg, a);
      break;
    case Op::Pow:
      if (cb && vb == 1) return a;
      if (cb && vb == 0) return one();
      if (cb && vb == 2) return binary(Op::Mul, a, a);
      break;
    case Op::Fmin:
    case Op::Fmax:
      if (a == b) return a;
      break;
    case Op::Eq:
    case Op::Le:
      if (a == b) return one();
      break;
    case Op::Ne:
    case Op::Lt:
      if (a == b) return zero();
      break;
    default: break;
  }
  if (is_commutative(op) && b < a) std::swap(a, b);  // canonical order merges a*b and b*a
  return intern(Node{op, a, b, -1, 0.0});
}

NodeId Graph::if_else(NodeId condition, NodeId if_true, NodeId if_false) {
  check_operand(condition);
  check_operand(if_true);
  check_operand(if_false);
  if (is_constant(condition)) return node(condition).value != 0.0 ? if_true : if_false;
  if (if_true == if_false) return if_true;
  return intern(Node{Op::IfElse, condition, if_true, if_false, 0.0});
}

NodeId Graph::apply(Op op, NodeId a, NodeId b, NodeId c) {
  if (op == Op::MulAdd || op == Op::MulSub || op == Op::MulRsub || op == Op::Return)
    throw std::logic_error("codegen::Graph: fused operations are not graph nodes");
  switch (arity(op)) {
    case 1: return unary(op, a);
    case 2: return binary(op, a, b);
    case 3: return if_else(a, b, c);
    default: throw std::logic_error(std::string("codegen::Graph::apply: ") + op_name(op));
  }
}

}  // namespace stride::codegen
