#include <stride/codegen/derivatives.hpp>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace stride::codegen {

namespace {

// -1 stands for a structural zero throughout.
NodeId add(Graph& g, NodeId a, NodeId b) {
  if (a < 0) return b;
  if (b < 0) return a;
  return g.binary(Op::Add, a, b);
}
NodeId mul(Graph& g, NodeId a, NodeId b) {
  if (a < 0 || b < 0) return -1;
  return g.binary(Op::Mul, a, b);
}
NodeId or_zero(Graph& g, NodeId a) { return a < 0 ? g.zero() : a; }
NodeId nonzero_or_none(const Graph& g, NodeId a) { return (a >= 0 && g.is_constant(a, 0.0)) ? -1 : a; }

// ∂y/∂(operand k) for the smooth operations; y is the node of n itself.
NodeId partial(Graph& g, const Node& n, NodeId y, int k) {
  switch (n.op) {
    case Op::Neg: return g.constant(-1.0);
    case Op::Add: return g.one();
    case Op::Sub: return k == 0 ? g.one() : g.constant(-1.0);
    case Op::Mul: return k == 0 ? n.b : n.a;
    case Op::Div:
      return k == 0 ? g.binary(Op::Div, g.one(), n.b)
                    : g.unary(Op::Neg, g.binary(Op::Div, y, n.b));
    case Op::Sin: return g.unary(Op::Cos, n.a);
    case Op::Cos: return g.unary(Op::Neg, g.unary(Op::Sin, n.a));
    case Op::Tan: return g.binary(Op::Add, g.one(), g.binary(Op::Mul, y, y));
    case Op::Exp: return y;
    case Op::Log: return g.binary(Op::Div, g.one(), n.a);
    case Op::Sqrt: return g.binary(Op::Div, g.constant(0.5), y);
    case Op::Tanh: return g.binary(Op::Sub, g.one(), g.binary(Op::Mul, y, y));
    case Op::Fabs: return g.unary(Op::Sign, n.a);
    case Op::Pow:
      return k == 0 ? g.binary(Op::Mul, n.b,
                               g.binary(Op::Pow, n.a, g.binary(Op::Sub, n.b, g.one())))
                    : g.binary(Op::Mul, y, g.unary(Op::Log, n.a));
    case Op::Atan2: {
      const NodeId r2 = g.binary(Op::Add, g.binary(Op::Mul, n.a, n.a), g.binary(Op::Mul, n.b, n.b));
      return k == 0 ? g.binary(Op::Div, n.b, r2) : g.unary(Op::Neg, g.binary(Op::Div, n.a, r2));
    }
    default: break;
  }
  throw std::logic_error(std::string("codegen: no partial derivative for ") + op_name(n.op));
}

bool has_zero_derivative(Op op) {
  return op == Op::Sign || op == Op::Lt || op == Op::Le || op == Op::Eq || op == Op::Ne;
}

// The condition under which a selecting op (fmin, fmax, if_else) takes its first branch,
// and the two branch operands.
struct Selection {
  NodeId condition, first, second;
};
Selection selection(Graph& g, const Node& n) {
  switch (n.op) {
    case Op::Fmin: return {g.binary(Op::Le, n.a, n.b), n.a, n.b};
    case Op::Fmax: return {g.binary(Op::Le, n.b, n.a), n.a, n.b};
    default: return {n.a, n.b, n.c};  // IfElse
  }
}
bool is_selection(Op op) { return op == Op::Fmin || op == Op::Fmax || op == Op::IfElse; }

std::vector<char> cone(const Graph& g, const std::vector<NodeId>& roots) {
  std::vector<char> needed(g.size(), 0);
  for (NodeId r : roots) needed[static_cast<std::size_t>(r)] = 1;
  for (std::size_t i = needed.size(); i-- > 0;) {
    if (!needed[i]) continue;
    const Node& n = g.node(static_cast<NodeId>(i));
    for (NodeId operand : {n.a, n.b, n.c})
      if (operand >= 0 && n.op != Op::Input) needed[static_cast<std::size_t>(operand)] = 1;
  }
  return needed;
}

}  // namespace

std::vector<NodeId> forward_tangents(Graph& g, const std::vector<NodeId>& outputs,
                                     const std::vector<std::pair<NodeId, NodeId>>& seeds) {
  const std::size_t size = g.size();
  const std::vector<char> needed = cone(g, outputs);
  std::vector<NodeId> tangent(size, -1);
  for (auto [node, seed] : seeds) tangent[static_cast<std::size_t>(node)] = add(g, tangent[static_cast<std::size_t>(node)], seed);
  for (std::size_t i = 0; i < size; ++i) {
    if (!needed[i]) continue;
    const Node n = g.node(static_cast<NodeId>(i));  // a copy: g grows below
    if (n.op == Op::Input || n.op == Op::Constant || has_zero_derivative(n.op)) continue;
    auto t = [&](NodeId operand) { return operand < 0 ? -1 : tangent[static_cast<std::size_t>(operand)]; };
    NodeId result = -1;
    if (is_selection(n.op)) {
      const Selection s = selection(g, n);
      const NodeId t1 = t(s.first), t2 = t(s.second);
      if (t1 >= 0 || t2 >= 0) result = g.if_else(s.condition, or_zero(g, t1), or_zero(g, t2));
    } else if (n.op == Op::Mul && n.a == n.b) {  // d(a²) = (2a) da: one product, not two
      const NodeId ta = t(n.a);
      if (ta >= 0) result = g.binary(Op::Mul, g.binary(Op::Mul, g.constant(2.0), n.a), ta);
    } else {
      const NodeId operands[2] = {n.a, n.b};
      for (int k = 0; k < arity(n.op); ++k) {
        const NodeId tk = t(operands[k]);
        if (tk >= 0) result = add(g, result, mul(g, partial(g, n, static_cast<NodeId>(i), k), tk));
      }
    }
    tangent[i] = nonzero_or_none(g, result);
  }
  std::vector<NodeId> out;
  out.reserve(outputs.size());
  for (NodeId o : outputs) out.push_back(tangent[static_cast<std::size_t>(o)]);
  return out;
}

std::vector<NodeId> reverse_adjoints(Graph& g,
                                     const std::vector<std::pair<NodeId, NodeId>>& output_seeds,
                                     const std::vector<NodeId>& wrt) {
  const std::size_t size = g.size();
  std::vector<NodeId> adjoint(size, -1);
  NodeId top = -1;
  for (auto [node, seed] : output_seeds) {
    adjoint[static_cast<std::size_t>(node)] = add(g, adjoint[static_cast<std::size_t>(node)], seed);
    top = std::max(top, node);
  }
  auto accumulate = [&](NodeId operand, NodeId contribution) {
    if (operand < 0 || contribution < 0 || g.is_constant(operand)) return;
    auto& a = adjoint[static_cast<std::size_t>(operand)];
    a = nonzero_or_none(g, add(g, a, contribution));
  };
  for (NodeId i = top; i >= 0; --i) {
    const NodeId bar = adjoint[static_cast<std::size_t>(i)];
    if (bar < 0) continue;
    const Node n = g.node(i);  // a copy: g grows below
    if (n.op == Op::Input || n.op == Op::Constant || has_zero_derivative(n.op)) continue;
    if (is_selection(n.op)) {
      const Selection s = selection(g, n);
      accumulate(s.first, g.if_else(s.condition, bar, g.zero()));
      accumulate(s.second, g.if_else(s.condition, g.zero(), bar));
      continue;
    }
    if (n.op == Op::Mul && n.a == n.b) {  // d(a²) = (2a) da
      accumulate(n.a, g.binary(Op::Mul, g.binary(Op::Mul, g.constant(2.0), n.a), bar));
      continue;
    }
    const NodeId operands[2] = {n.a, n.b};
    for (int k = 0; k < arity(n.op); ++k)
      if (!g.is_constant(operands[k])) accumulate(operands[k], mul(g, partial(g, n, i, k), bar));
  }
  std::vector<NodeId> out;
  out.reserve(wrt.size());
  for (NodeId w : wrt) out.push_back(w < static_cast<NodeId>(size) ? adjoint[static_cast<std::size_t>(w)] : -1);
  return out;
}

std::vector<NodeId> input_nodes(const Function& f, const std::vector<int>& wrt) {
  std::vector<NodeId> nodes;
  for (int i : wrt) {
    if (i < 0 || i >= f.n_in())
      throw std::invalid_argument("codegen: " + f.name() + " has no input " + std::to_string(i));
    for (int e = 0; e < f.input(i).size; ++e) nodes.push_back(f.graph().input(i, e));
  }
  return nodes;
}

namespace {

struct Entry {
  int row, col;
  NodeId node;
};

Function::Output sparse_output(std::string name, int rows, int cols, const std::vector<Entry>& entries) {
  std::vector<std::pair<int, int>> positions;
  for (const Entry& e : entries) positions.emplace_back(e.row, e.col);
  std::vector<int> order;
  Function::Output out{std::move(name), Sparsity::from_entries(rows, cols, positions, &order), {}};
  for (int k : order) out.nonzeros.push_back(entries[static_cast<std::size_t>(k)].node);
  return out;
}

const Function::Output& column_output(const Function& f, int output) {
  if (output < 0 || output >= f.n_out())
    throw std::invalid_argument("codegen: " + f.name() + " has no output " + std::to_string(output));
  const Function::Output& out = f.output(output);
  if (out.sparsity.cols != 1)
    throw std::invalid_argument("codegen: output " + out.name + " of " + f.name() +
                                " is not a column vector");
  return out;
}

// Sparse Jacobian entries of a column output's nonzeros with respect to the nodes `wrt`.
std::vector<Entry> jacobian_entries(Graph& g, const Function::Output& out,
                                    const std::vector<NodeId>& wrt, AdMode mode) {
  const int rows = static_cast<int>(out.nonzeros.size());
  const int cols = static_cast<int>(wrt.size());
  if (mode == AdMode::Automatic) mode = cols <= rows ? AdMode::Forward : AdMode::Reverse;
  std::vector<Entry> entries;
  if (mode == AdMode::Forward) {
    for (int j = 0; j < cols; ++j) {
      const std::vector<NodeId> column = forward_tangents(g, out.nonzeros, {{wrt[static_cast<std::size_t>(j)], g.one()}});
      for (int k = 0; k < rows; ++k)
        if (column[static_cast<std::size_t>(k)] >= 0)
          entries.push_back({out.sparsity.rowind[static_cast<std::size_t>(k)], j, column[static_cast<std::size_t>(k)]});
    }
  } else {
    for (int k = 0; k < rows; ++k) {
      const std::vector<NodeId> row = reverse_adjoints(g, {{out.nonzeros[static_cast<std::size_t>(k)], g.one()}}, wrt);
      for (int j = 0; j < cols; ++j)
        if (row[static_cast<std::size_t>(j)] >= 0)
          entries.push_back({out.sparsity.rowind[static_cast<std::size_t>(k)], j, row[static_cast<std::size_t>(j)]});
    }
  }
  return entries;
}

}  // namespace

Function jacobian(const Function& f, int output, const std::vector<int>& wrt,
                  const std::string& name, AdMode mode) {
  const Function::Output& out = column_output(f, output);
  const std::vector<NodeId> vars = input_nodes(f, wrt);
  const std::vector<Entry> entries = jacobian_entries(f.graph(), out, vars, mode);
  return Function(name, f.shared_graph(), f.inputs(),
                  {out, sparse_output("jacobian", out.sparsity.rows, static_cast<int>(vars.size()), entries)});
}

Function adjoint(const Function& f, int output, const std::vector<int>& wrt, const std::string& name) {
  const Function::Output& out = column_output(f, output);
  Graph& g = f.graph();
  std::vector<Function::Input> inputs = f.inputs();
  const int seed = static_cast<int>(inputs.size());
  inputs.push_back({"seed", out.sparsity.rows});
  std::vector<std::pair<NodeId, NodeId>> seeds;
  for (std::size_t k = 0; k < out.nonzeros.size(); ++k)
    seeds.emplace_back(out.nonzeros[k], g.input(seed, out.sparsity.rowind[k]));
  const std::vector<NodeId> vars = input_nodes(f, wrt);
  const std::vector<NodeId> adjoints = reverse_adjoints(g, seeds, vars);
  std::vector<Entry> entries;
  for (std::size_t j = 0; j < adjoints.size(); ++j)
    if (adjoints[j] >= 0) entries.push_back({static_cast<int>(j), 0, adjoints[j]});
  return Function(name, f.shared_graph(), std::move(inputs),
                  {out, sparse_output("adjoint", static_cast<int>(vars.size()), 1, entries)});
}

Function lagrangian_hessian(const Function& f, int objective, int constraints,
                            const std::vector<int>& wrt, const std::string& name) {
  Graph& g = f.graph();
  std::vector<Function::Input> inputs = f.inputs();
  std::vector<std::pair<NodeId, NodeId>> seeds;
  if (objective >= 0) {
    const Function::Output& obj = column_output(f, objective);
    if (obj.sparsity.rows != 1)
      throw std::invalid_argument("codegen: objective " + obj.name + " of " + f.name() + " is not scalar");
    const NodeId sigma = g.input(static_cast<int>(inputs.size()), 0);
    inputs.push_back({"sigma", 1});
    if (!obj.nonzeros.empty()) seeds.emplace_back(obj.nonzeros[0], sigma);
  }
  if (constraints >= 0) {
    const Function::Output& con = column_output(f, constraints);
    const int index = static_cast<int>(inputs.size());
    inputs.push_back({"lambda", con.sparsity.rows});
    for (std::size_t k = 0; k < con.nonzeros.size(); ++k)
      seeds.emplace_back(con.nonzeros[k], g.input(index, con.sparsity.rowind[k]));
  }
  const std::vector<NodeId> vars = input_nodes(f, wrt);
  std::vector<NodeId> gradient = reverse_adjoints(g, seeds, vars);
  const int n = static_cast<int>(vars.size());
  // Forward over reverse, one column at a time; only the lower triangle is kept.
  std::vector<NodeId> live_gradient;
  std::vector<int> live_rows;
  for (int i = 0; i < n; ++i)
    if (gradient[static_cast<std::size_t>(i)] >= 0) {
      live_gradient.push_back(gradient[static_cast<std::size_t>(i)]);
      live_rows.push_back(i);
    }
  std::vector<Entry> entries;
  for (int j = 0; j < n && !live_gradient.empty(); ++j) {
    const std::vector<NodeId> column = forward_tangents(g, live_gradient, {{vars[static_cast<std::size_t>(j)], g.one()}});
    for (std::size_t k = 0; k < column.size(); ++k)
      if (live_rows[k] >= j && column[k] >= 0) entries.push_back({live_rows[k], j, column[k]});
  }
  return Function(name, f.shared_graph(), std::move(inputs), {sparse_output("hessian", n, n, entries)});
}

Function gauss_newton(const Function& f, int residual, const std::vector<int>& wrt,
                      const std::string& name) {
  const Function::Output& res = column_output(f, residual);
  Graph& g = f.graph();
  const std::vector<NodeId> vars = input_nodes(f, wrt);
  const int n = static_cast<int>(vars.size());
  const std::vector<Entry> jac = jacobian_entries(g, res, vars, AdMode::Automatic);
  std::vector<Function::Input> inputs = f.inputs();
  const int weights = static_cast<int>(inputs.size());
  inputs.push_back({"weights", res.sparsity.rows});

  std::vector<NodeId> residual_of_row(static_cast<std::size_t>(res.sparsity.rows), -1);
  for (std::size_t k = 0; k < res.nonzeros.size(); ++k)
    residual_of_row[static_cast<std::size_t>(res.sparsity.rowind[k])] = res.nonzeros[k];
  std::vector<std::vector<Entry>> by_row(static_cast<std::size_t>(res.sparsity.rows));
  for (const Entry& e : jac) by_row[static_cast<std::size_t>(e.row)].push_back(e);

  std::vector<NodeId> gradient(static_cast<std::size_t>(n), -1);
  std::map<std::pair<int, int>, NodeId> hessian;  // (row, col), row >= col
  for (int r = 0; r < res.sparsity.rows; ++r) {
    const auto& row = by_row[static_cast<std::size_t>(r)];
    if (row.empty()) continue;
    const NodeId w = g.input(weights, r);
    const NodeId wr = g.binary(Op::Mul, w, residual_of_row[static_cast<std::size_t>(r)]);
    for (const Entry& a : row) {
      gradient[static_cast<std::size_t>(a.col)] = add(g, gradient[static_cast<std::size_t>(a.col)], g.binary(Op::Mul, wr, a.node));
      const NodeId wa = g.binary(Op::Mul, w, a.node);
      for (const Entry& b : row) {
        if (b.col > a.col) continue;
        auto [it, inserted] = hessian.try_emplace({a.col, b.col}, -1);
        it->second = add(g, it->second, g.binary(Op::Mul, wa, b.node));
      }
    }
  }
  std::vector<Entry> hess;
  for (auto [pos, node] : hessian)
    if (nonzero_or_none(g, node) >= 0) hess.push_back({pos.first, pos.second, node});
  Function::Output grad{"gradient", Sparsity::dense(n, 1), {}};
  for (NodeId node : gradient) grad.nonzeros.push_back(or_zero(g, node));
  return Function(name, f.shared_graph(), std::move(inputs),
                  {res, sparse_output("jacobian", res.sparsity.rows, n, jac), std::move(grad),
                   sparse_output("hessian", n, n, hess)});
}

}  // namespace stride::codegen
