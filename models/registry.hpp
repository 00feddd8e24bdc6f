#pragma once
// The shipped models: one list, used by `stride codegen`, the build-time generator and the
// test factory (every codegen test runs over all of them, so a model added here is tested).
#include <functional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <stride/codegen/function.hpp>
#include <stride/models/cart_pole.hpp>
#include <stride/models/contact_force_edges.hpp>
#include <stride/models/point_mass_acceleration_3d.hpp>
#include <stride/models/hanging_chain.hpp>
#include <stride/models/jerk_point_mass.hpp>
#include <stride/models/lipm_walking.hpp>
#include <stride/models/point_mass_3d.hpp>

namespace stride::models {

/// The shipped model types, for typed tests and benchmarks.
using ShippedModelTypes =
    std::tuple<JerkPointMass, LipmWalking, PointMass3d, ContactForceEdges, ContactForceEdges2, PointMassAcceleration3d, CartPole, HangingChain<1>, HangingChain<2>,
               HangingChain<3>, HangingChain<4>, HangingChain<5>, HangingChain<6>,
               HangingChain<7>, HangingChain<8>>;

struct ShippedModel {
  std::string name;
  std::string description;
  int nx, nu, np, nr, nr_terminal, nh;
  /// ocp::model_functions plus rk4_step and rk4_step_jacobian, traced with default constants.
  std::function<std::vector<codegen::Function>()> functions;
};

const std::vector<ShippedModel>& shipped_models();
/// Throws std::invalid_argument listing the known names if `name` is not shipped.
const ShippedModel& find_shipped_model(std::string_view name);

/// The C symbol of a shipped model's generated function: stride_<model>_<function>.
std::string generated_symbol(std::string_view model, std::string_view function);

/// Emits the C of every function of `model` into DIR/<model>.c and DIR/<model>.h.
void write_generated_code(const ShippedModel& model, const std::string& dir);

}  // namespace stride::models
