#pragma once
// Algorithmic differentiation by source transformation: every derivative is a new set of
// nodes in the same graph, so it is simplified, merged and emitted like any other function.
#include <string>
#include <vector>

#include <stride/codegen/function.hpp>

namespace stride::codegen {

enum class AdMode { Automatic, Forward, Reverse };

/// Forward mode: tangents of `outputs` given tangents of input nodes (`seeds`, pairs of an
/// Input node and its tangent node). A tangent of -1 means structurally zero.
std::vector<NodeId> forward_tangents(Graph& graph, const std::vector<NodeId>& outputs,
                                     const std::vector<std::pair<NodeId, NodeId>>& seeds);

/// Reverse mode: adjoints of the nodes `wrt` given adjoints of `outputs` (pairs of an output
/// node and its adjoint node). Returns -1 for structurally zero adjoints.
std::vector<NodeId> reverse_adjoints(Graph& graph,
                                     const std::vector<std::pair<NodeId, NodeId>>& output_seeds,
                                     const std::vector<NodeId>& wrt);

/// The nodes of the input elements of `wrt` (concatenated), as Input nodes of f's graph.
std::vector<NodeId> input_nodes(const Function& f, const std::vector<int>& wrt);

/// Function with f's inputs and outputs (value, jacobian): the value of output `output` and
/// its sparse Jacobian with respect to the concatenation of the inputs `wrt`.
Function jacobian(const Function& f, int output, const std::vector<int>& wrt,
                  const std::string& name, AdMode mode = AdMode::Automatic);

/// Reverse mode as a function: f's inputs and a "seed" [rows of output `output`]; outputs that
/// output's value and "adjoint" = (∂output/∂wrt)ᵀ seed, a column over the concatenation of the
/// inputs `wrt` (the vector–Jacobian product an adjoint sensitivity or a gradient needs).
Function adjoint(const Function& f, int output, const std::vector<int>& wrt, const std::string& name);

/// Hessian of the Lagrangian σ f + λᵀ c with respect to the concatenation of the inputs `wrt`,
/// lower triangle, sparse. f = scalar output `objective` (or -1 for none), c = output
/// `constraints` (or -1). Inputs: f's inputs, then "sigma" (if objective) and "lambda"
/// (if constraints). Output: "hessian".
Function lagrangian_hessian(const Function& f, int objective, int constraints,
                            const std::vector<int>& wrt, const std::string& name);

/// Gauss-Newton for the weighted least-squares cost ½ Σ wᵢ rᵢ², r = output `residual`:
/// inputs f's inputs then "weights"; outputs (residual, jacobian J, gradient Jᵀ W r,
/// hessian Jᵀ W J lower triangle), derivatives with respect to the inputs `wrt`.
Function gauss_newton(const Function& f, int residual, const std::vector<int>& wrt,
                      const std::string& name);

}  // namespace stride::codegen
