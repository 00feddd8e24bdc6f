#include <stride/codegen/tape.hpp>

#include <algorithm>
#include <vector>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace stride::codegen {

Tape::Tape(const Function& f) {
  const Graph& g = f.graph();
  // Registers of the inputs.
  int next = 0;
  for (const Function::Input& in : f.inputs()) {
    input_offset_.push_back(next);
    input_size_.push_back(in.size);
    next += in.size;
  }
  constant_offset_ = next;

  // The operations the outputs need, in topological (id) order.
  std::vector<char> needed(g.size(), 0);
  for (const auto& out : f.outputs())
    for (NodeId id : out.nonzeros) needed[static_cast<std::size_t>(id)] = 1;
  for (std::size_t i = needed.size(); i-- > 0;) {
    if (!needed[i]) continue;
    const Node& n = g.node(static_cast<NodeId>(i));
    if (n.op == Op::Input) continue;
    for (NodeId operand : {n.a, n.b, n.c})
      if (operand >= 0) needed[static_cast<std::size_t>(operand)] = 1;
  }

  std::vector<std::int32_t> reg(g.size(), -1);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!needed[i]) continue;
    const Node& n = g.node(static_cast<NodeId>(i));
    if (n.op == Op::Input) reg[i] = input_offset_[static_cast<std::size_t>(n.a)] + n.b;
    if (n.op == Op::Constant) {
      reg[i] = constant_offset_ + static_cast<std::int32_t>(constants_.size());
      constants_.push_back(n.value);
    }
  }
  temporary_offset_ = constant_offset_ + static_cast<int>(constants_.size());

  // The instructions, one per operation node, except that a product read only by a sum or
  // difference is fused into it (a*b + c, a*b - c, c - a*b): fewer dispatches and register
  // round trips, the same floating-point operations in the same order.
  std::vector<int> readers(g.size(), 0);
  std::vector<char> is_output(g.size(), 0);
  for (const auto& out : f.outputs())
    for (NodeId id : out.nonzeros) is_output[static_cast<std::size_t>(id)] = 1;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Node& n = g.node(static_cast<NodeId>(i));
    if (!needed[i] || n.op == Op::Input || n.op == Op::Constant) continue;
    for (NodeId operand : {n.a, n.b, n.c})
      if (operand >= 0) ++readers[static_cast<std::size_t>(operand)];
  }
  auto fusable = [&](NodeId id) {
    return g.node(id).op == Op::Mul && readers[static_cast<std::size_t>(id)] == 1 &&
           !is_output[static_cast<std::size_t>(id)];
  };
  struct Pending {
    std::size_t node;
    Op op;
    NodeId operands[3];
  };
  std::vector<Pending> pending;
  std::vector<char> fused(g.size(), 0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Node& n = g.node(static_cast<NodeId>(i));
    if (!needed[i] || n.op == Op::Input || n.op == Op::Constant) continue;
    Pending p{i, n.op, {n.a, n.b, n.c}};
    if ((n.op == Op::Add || n.op == Op::Sub) && n.a != n.b) {
      if (fusable(n.a)) {  // a*b + c, a*b - c
        const Node& m = g.node(n.a);
        p = {i, n.op == Op::Add ? Op::MulAdd : Op::MulSub, {m.a, m.b, n.b}};
        fused[static_cast<std::size_t>(n.a)] = 1;
      } else if (fusable(n.b)) {  // c + a*b, c - a*b
        const Node& m = g.node(n.b);
        p = {i, n.op == Op::Add ? Op::MulAdd : Op::MulRsub, {m.a, m.b, n.a}};
        fused[static_cast<std::size_t>(n.b)] = 1;
      }
    }
    pending.push_back(p);
  }
  std::erase_if(pending, [&](const Pending& p) { return fused[p.node]; });

  // Last reader of each node; outputs stay live to the end.
  std::vector<std::size_t> last_use(g.size(), 0);
  for (const Pending& p : pending)
    for (NodeId operand : p.operands)
      if (operand >= 0) last_use[static_cast<std::size_t>(operand)] = p.node;
  for (const auto& out : f.outputs())
    for (NodeId id : out.nonzeros) last_use[static_cast<std::size_t>(id)] = g.size();

  // Linear-scan allocation of temporaries: free a register after its node's last reader.
  std::vector<std::int32_t> free_registers;
  std::vector<std::vector<NodeId>> expiring(g.size() + 1);
  int temporaries = 0;
  auto reg_of = [&](NodeId id) { return id >= 0 ? reg[static_cast<std::size_t>(id)] : 0; };
  for (const Pending& p : pending) {
    const std::size_t i = p.node;
    Instruction ins{p.op, 0, reg_of(p.operands[0]), reg_of(p.operands[1]), reg_of(p.operands[2])};
    // Operands whose last reader is this node free their registers before the result is
    // allocated, so the result may reuse one (dst == operand is safe: operands are read first).
    for (NodeId expired : expiring[i]) free_registers.push_back(reg[static_cast<std::size_t>(expired)]);
    if (free_registers.empty()) {
      reg[i] = temporary_offset_ + temporaries++;
    } else {
      reg[i] = free_registers.back();
      free_registers.pop_back();
    }
    ins.dst = reg[i];
    code_.push_back(ins);
    if (last_use[i] < g.size()) expiring[last_use[i]].push_back(static_cast<NodeId>(i));
  }
  work_size_ = temporary_offset_ + temporaries;
  code_.push_back(Instruction{Op::Return, 0, 0, 0, 0});

  for (const auto& out : f.outputs()) {
    std::vector<std::int32_t> regs;
    for (NodeId id : out.nonzeros) regs.push_back(reg[static_cast<std::size_t>(id)]);
    output_registers_.push_back(std::move(regs));
    output_sparsity_.push_back(out.sparsity);
  }
}

namespace {

// The instruction loop. With GCC/Clang, direct threading (a jump table of label addresses,
// one indirect jump per handler) dispatches markedly faster than a switch; elsewhere a switch.
void run(const Instruction* pc, const Instruction* end, double* w) {
#if defined(__GNUC__)
  static const void* const handlers[] = {
      &&op_invalid, &&op_invalid,  // Constant, Input: never instructions
      &&op_neg, &&op_sin, &&op_cos, &&op_tan, &&op_exp, &&op_log, &&op_sqrt, &&op_tanh,
      &&op_fabs, &&op_sign, &&op_add, &&op_sub, &&op_mul, &&op_div, &&op_pow, &&op_atan2,
      &&op_fmin, &&op_fmax, &&op_lt, &&op_le, &&op_eq, &&op_ne, &&op_if_else,
      &&op_mul_add, &&op_mul_sub, &&op_mul_rsub, &&op_return};
  static_assert(sizeof(handlers) / sizeof(handlers[0]) == static_cast<std::size_t>(Op::Return) + 1);
#define STRIDE_NEXT \
  goto* handlers[static_cast<std::size_t>((++pc)->op)]
#define STRIDE_OP(label, expression) \
  label:                             \
  w[pc->dst] = (expression);         \
  STRIDE_NEXT;
  (void)end;  // the tape ends with a Return instruction
  goto* handlers[static_cast<std::size_t>(pc->op)];
  STRIDE_OP(op_neg, -w[pc->a])
  STRIDE_OP(op_sin, std::sin(w[pc->a]))
  STRIDE_OP(op_cos, std::cos(w[pc->a]))
  STRIDE_OP(op_tan, std::tan(w[pc->a]))
  STRIDE_OP(op_exp, std::exp(w[pc->a]))
  STRIDE_OP(op_log, std::log(w[pc->a]))
  STRIDE_OP(op_sqrt, std::sqrt(w[pc->a]))
  STRIDE_OP(op_tanh, std::tanh(w[pc->a]))
  STRIDE_OP(op_fabs, std::fabs(w[pc->a]))
  STRIDE_OP(op_sign, w[pc->a] > 0 ? 1.0 : (w[pc->a] < 0 ? -1.0 : 0.0))
  STRIDE_OP(op_add, w[pc->a] + w[pc->b])
  STRIDE_OP(op_sub, w[pc->a] - w[pc->b])
  STRIDE_OP(op_mul, w[pc->a] * w[pc->b])
  STRIDE_OP(op_div, w[pc->a] / w[pc->b])
  STRIDE_OP(op_pow, std::pow(w[pc->a], w[pc->b]))
  STRIDE_OP(op_atan2, std::atan2(w[pc->a], w[pc->b]))
  STRIDE_OP(op_fmin, std::fmin(w[pc->a], w[pc->b]))
  STRIDE_OP(op_fmax, std::fmax(w[pc->a], w[pc->b]))
  STRIDE_OP(op_lt, w[pc->a] < w[pc->b] ? 1.0 : 0.0)
  STRIDE_OP(op_le, w[pc->a] <= w[pc->b] ? 1.0 : 0.0)
  STRIDE_OP(op_eq, w[pc->a] == w[pc->b] ? 1.0 : 0.0)
  STRIDE_OP(op_ne, w[pc->a] != w[pc->b] ? 1.0 : 0.0)
  STRIDE_OP(op_if_else, w[pc->a] != 0.0 ? w[pc->b] : w[pc->c])
  STRIDE_OP(op_mul_add, w[pc->a] * w[pc->b] + w[pc->c])
  STRIDE_OP(op_mul_sub, w[pc->a] * w[pc->b] - w[pc->c])
  STRIDE_OP(op_mul_rsub, w[pc->c] - w[pc->a] * w[pc->b])
op_return:
  return;
op_invalid:
  throw std::logic_error("codegen::Tape: corrupt instruction");
#undef STRIDE_OP
#undef STRIDE_NEXT
#else
  for (; pc != end && pc->op != Op::Return; ++pc) {
    const double a = w[pc->a];
    double r = 0.0;
    switch (pc->op) {
      case Op::Neg: r = -a; break;
      case Op::Sin: r = std::sin(a); break;
      case Op::Cos: r = std::cos(a); break;
      case Op::Tan: r = std::tan(a); break;
      case Op::Exp: r = std::exp(a); break;
      case Op::Log: r = std::log(a); break;
      case Op::Sqrt: r = std::sqrt(a); break;
      case Op::Tanh: r = std::tanh(a); break;
      case Op::Fabs: r = std::fabs(a); break;
      case Op::Sign: r = a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0); break;
      case Op::Add: r = a + w[pc->b]; break;
      case Op::Sub: r = a - w[pc->b]; break;
      case Op::Mul: r = a * w[pc->b]; break;
      case Op::Div: r = a / w[pc->b]; break;
      case Op::Pow: r = std::pow(a, w[pc->b]); break;
      case Op::Atan2: r = std::atan2(a, w[pc->b]); break;
      case Op::Fmin: r = std::fmin(a, w[pc->b]); break;
      case Op::Fmax: r = std::fmax(a, w[pc->b]); break;
      case Op::Lt: r = a < w[pc->b] ? 1.0 : 0.0; break;
      case Op::Le: r = a <= w[pc->b] ? 1.0 : 0.0; break;
      case Op::Eq: r = a == w[pc->b] ? 1.0 : 0.0; break;
      case Op::Ne: r = a != w[pc->b] ? 1.0 : 0.0; break;
      case Op::IfElse: r = a != 0.0 ? w[pc->b] : w[pc->c]; break;
      case Op::MulAdd: r = a * w[pc->b] + w[pc->c]; break;
      case Op::MulSub: r = a * w[pc->b] - w[pc->c]; break;
      case Op::MulRsub: r = w[pc->c] - a * w[pc->b]; break;
      default: throw std::logic_error("codegen::Tape: corrupt instruction");
    }
    w[pc->dst] = r;
  }
#endif
}

}  // namespace

void Tape::eval(const double* const* arg, double* const* res, double* w) const {
  // Element loops, not memcpy: the blocks are a few doubles, where a library call costs more
  // than the copy.
  for (std::size_t i = 0; i < input_offset_.size(); ++i) {
    const double* in = arg[i];
    double* to = w + input_offset_[i];
    for (int k = 0, n = input_size_[i]; k < n; ++k) to[k] = in[k];
  }
  const double* constants = constants_.data();
  double* to = w + constant_offset_;
  for (std::size_t k = 0, n = constants_.size(); k < n; ++k) to[k] = constants[k];
  run(code_.data(), code_.data() + code_.size(), w);
  for (std::size_t j = 0; j < output_registers_.size(); ++j) {
    double* out = res[j];
    if (!out) continue;
    const auto& regs = output_registers_[j];
    for (std::size_t k = 0; k < regs.size(); ++k) out[k] = w[regs[k]];
  }
}

}  // namespace stride::codegen
