#include "codegen/tape.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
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

  // Last reader of each node; outputs stay live to the end.
  std::vector<std::size_t> last_use(g.size(), 0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!needed[i]) continue;
    const Node& n = g.node(static_cast<NodeId>(i));
    if (n.op == Op::Input || n.op == Op::Constant) continue;
    for (NodeId operand : {n.a, n.b, n.c})
      if (operand >= 0) last_use[static_cast<std::size_t>(operand)] = i;
  }
  for (const auto& out : f.outputs())
    for (NodeId id : out.nonzeros) last_use[static_cast<std::size_t>(id)] = g.size();

  // Linear-scan allocation of temporaries: free a register after its node's last reader.
  std::vector<std::int32_t> free_registers;
  std::vector<std::vector<NodeId>> expiring(g.size() + 1);
  int temporaries = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!needed[i]) continue;
    const Node& n = g.node(static_cast<NodeId>(i));
    if (n.op == Op::Input || n.op == Op::Constant) continue;
    Instruction ins{n.op, 0, n.a >= 0 ? reg[static_cast<std::size_t>(n.a)] : 0,
                    n.b >= 0 ? reg[static_cast<std::size_t>(n.b)] : 0,
                    n.c >= 0 ? reg[static_cast<std::size_t>(n.c)] : 0};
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

  for (const auto& out : f.outputs()) {
    std::vector<std::int32_t> regs;
    for (NodeId id : out.nonzeros) regs.push_back(reg[static_cast<std::size_t>(id)]);
    output_registers_.push_back(std::move(regs));
    output_sparsity_.push_back(out.sparsity);
  }
}

void Tape::eval(const double* const* arg, double* const* res, double* w) const {
  for (std::size_t i = 0; i < input_offset_.size(); ++i)
    if (input_size_[i] > 0)
      std::memcpy(w + input_offset_[i], arg[i], sizeof(double) * static_cast<std::size_t>(input_size_[i]));
  if (!constants_.empty())
    std::memcpy(w + constant_offset_, constants_.data(), sizeof(double) * constants_.size());
  for (const Instruction& in : code_) {
    const double a = w[in.a];
    double r;
    switch (in.op) {
      case Op::Add: r = a + w[in.b]; break;
      case Op::Sub: r = a - w[in.b]; break;
      case Op::Mul: r = a * w[in.b]; break;
      case Op::Div: r = a / w[in.b]; break;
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
      case Op::Pow: r = std::pow(a, w[in.b]); break;
      case Op::Atan2: r = std::atan2(a, w[in.b]); break;
      case Op::Fmin: r = std::fmin(a, w[in.b]); break;
      case Op::Fmax: r = std::fmax(a, w[in.b]); break;
      case Op::Lt: r = a < w[in.b] ? 1.0 : 0.0; break;
      case Op::Le: r = a <= w[in.b] ? 1.0 : 0.0; break;
      case Op::Eq: r = a == w[in.b] ? 1.0 : 0.0; break;
      case Op::Ne: r = a != w[in.b] ? 1.0 : 0.0; break;
      case Op::IfElse: r = a != 0.0 ? w[in.b] : w[in.c]; break;
      default: r = 0.0; break;  // Constant/Input never appear as instructions
    }
    w[in.dst] = r;
  }
  for (std::size_t j = 0; j < output_registers_.size(); ++j) {
    double* out = res[j];
    if (!out) continue;
    const auto& regs = output_registers_[j];
    for (std::size_t k = 0; k < regs.size(); ++k) out[k] = w[regs[k]];
  }
}

}  // namespace stride::codegen
