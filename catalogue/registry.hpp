#pragma once
// The model catalogue: the shipped models, and any a program registers, by name. Used by
// `stride codegen`, the build-time generator (stride-modelgen, stride_add_model_codegen) and the
// test factory (every codegen test runs over all shipped models, so a model added here is tested).
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <stride/codegen/derivatives.hpp>
#include <stride/codegen/function.hpp>
#include <stride/integrators/erk.hpp>
#include <stride/models/cart_pole.hpp>
#include <stride/models/contact_force_edges.hpp>
#include <stride/models/hanging_chain.hpp>
#include <stride/models/jerk_point_mass.hpp>
#include <stride/models/lipm_walking.hpp>
#include <stride/models/point_mass_3d.hpp>
#include <stride/models/point_mass_acceleration_3d.hpp>
#include <stride/ocp/model_functions.hpp>

namespace stride::catalogue {

/// The shipped model types, for typed tests and benchmarks.
using ShippedModelTypes =
    std::tuple<models::JerkPointMass, models::LipmWalking, models::PointMass3d, models::ContactForceEdges,
               models::ContactForceEdges2, models::MultiParticle, models::MultiParticle2,
               models::PointMassAcceleration3d, models::CartPole,
               models::HangingChain<1>, models::HangingChain<2>, models::HangingChain<3>, models::HangingChain<4>,
               models::HangingChain<5>, models::HangingChain<6>, models::HangingChain<7>, models::HangingChain<8>>;

struct ModelEntry {
  std::string name;
  std::string description;
  int nx, nu, np, nr, nr_terminal, nh;
  /// ocp::model_functions plus rk4_step and rk4_step_jacobian, traced with default constants.
  std::function<std::vector<codegen::Function>()> functions;
  /// integrator_code_functions for a Butcher table and a number of substeps; empty: the model
  /// has none (an entry not made by model_entry).
  std::function<std::vector<codegen::Function>(const integrators::ButcherTable&, int)> integrator_functions = {};
};

/// The functions stride generates for a model: ocp::model_functions and one RK4 step
/// F(x, u, p; h) with its Jacobian w.r.t. (x, u, p) (integrators/erk.hpp).
template <class M>
std::vector<codegen::Function> model_code_functions(const M& model = M{}) {
  std::vector<codegen::Function> fs = ocp::model_functions(model);
  const codegen::Function step = integrators::erk_map(model, integrators::ButcherTable::rk4(), 1, "rk4_step");
  fs.push_back(step);
  fs.push_back(codegen::jacobian(step, 0, {0, 1, 2}, "rk4_step_jacobian"));
  return fs;
}

/// What the ERK integrator evaluates (integrators/erk.hpp), for users' own C code: the map
/// F(x, u, p; h) of `substeps` steps of `table` (erk_step), its Jacobian w.r.t. (x, u, p)
/// (erk_step_jacobian) and its adjoint (erk_step_adjoint: inputs x, u, p, h and a seed μ [nx],
/// outputs x_next and (∂F/∂(x, u, p))ᵀ μ, the vector–Jacobian product of a backward sweep).
template <class M>
std::vector<codegen::Function> integrator_code_functions(const integrators::ButcherTable& table, int substeps,
                                                         const M& model = M{}) {
  const codegen::Function step = integrators::erk_map(model, table, substeps, "erk_step");
  return {step, codegen::jacobian(step, 0, {0, 1, 2}, "erk_step_jacobian"),
          codegen::adjoint(step, 0, {0, 1, 2}, "erk_step_adjoint")};
}

/// The catalogue entry of model type M (named M::name, traced with its default constants).
template <class M>
ModelEntry model_entry(std::string description) {
  return {std::string(M::name), std::move(description), M::nx, M::nu, M::np, M::nr,
          M::nr_terminal, M::nh, [] { return model_code_functions<M>(); },
          [](const integrators::ButcherTable& table, int substeps) {
            return integrator_code_functions<M>(table, substeps);
          }};
}

/// The models stride ships, in a fixed order.
const std::vector<ModelEntry>& shipped_models();
/// Adds a program's own model to the catalogue (`stride codegen --model NAME` then knows it).
/// Throws std::invalid_argument if the name is empty, not a C identifier or already taken.
void register_model(ModelEntry model);
/// The shipped models followed by the registered ones.
std::vector<const ModelEntry*> all_models();
/// Throws std::invalid_argument listing the known names if no model is called `name`.
const ModelEntry& find_model(std::string_view name);

/// The C symbol of a model's generated function: stride_<model>_<function>.
std::string generated_symbol(std::string_view model, std::string_view function);

/// An ERK scheme whose integrator_code_functions `stride codegen` adds to a model's code.
struct ErkCode {
  std::string table = "rk4";  // ButcherTable::by_name
  int substeps = 1;
};

/// Emits the C of every function of `model` into DIR/<model>.c and DIR/<model>.h, with `erk`
/// also its integrator_code_functions. With `with_table`, the files also define
/// stride_<model>_functions[] and stride_<model>_functions_count (codegen/c_abi.h), for
/// codegen::compiled_functions. Throws std::invalid_argument for an unknown table, substeps < 1
/// or a model without integrator functions.
void write_generated_code(const ModelEntry& model, const std::filesystem::path& dir, bool with_table = false,
                          const ErkCode* erk = nullptr);

/// The documented C++ call behind stride_add_model_codegen (cmake/strideCodegen.cmake):
/// writes DIR/STEM.c and DIR/STEM.h for model type M, with the function table, every symbol
/// named stride_STEM_<function>. STEM defaults to M::name.
template <class M>
void write_model_code(const std::filesystem::path& dir, std::string stem = std::string(M::name)) {
  ModelEntry entry = model_entry<M>("");
  entry.name = std::move(stem);
  write_generated_code(entry, dir, true);
}

}  // namespace stride::catalogue
