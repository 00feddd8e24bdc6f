#include <stride/models/registry.hpp>

#include <stdexcept>

#include <stride/codegen/c_emitter.hpp>
#include <stride/integrators/erk.hpp>
#include <stride/ocp/model_functions.hpp>

namespace stride::models {

namespace {

// The model's functions (ocp/model_functions.hpp) and one RK4 step F(x, u, p; h) with its
// Jacobian w.r.t. (x, u, p) (integrators/erk.hpp).
template <class M>
std::vector<codegen::Function> shipped_functions() {
  std::vector<codegen::Function> fs = ocp::model_functions(M{});
  const codegen::Function step = integrators::erk_map(M{}, integrators::ButcherTable::rk4(), 1, "rk4_step");
  fs.push_back(step);
  fs.push_back(codegen::jacobian(step, 0, {0, 1, 2}, "rk4_step_jacobian"));
  return fs;
}

template <class M>
ShippedModel entry(std::string description) {
  return {std::string(M::name), std::move(description), M::nx, M::nu, M::np, M::nr,
          M::nr_terminal, M::nh, shipped_functions<M>};
}

template <int... NMF>
void add_chains(std::vector<ShippedModel>& list, std::integer_sequence<int, NMF...>) {
  (list.push_back(entry<HangingChain<NMF + 1>>(
       "hanging chain of masses (acados/ACADO NMPC benchmark), " + std::to_string(NMF + 1) +
       " point(s) with states, the last one actuated")),
   ...);
}

}  // namespace

const std::vector<ShippedModel>& shipped_models() {
  static const std::vector<ShippedModel> list = [] {
    std::vector<ShippedModel> l;
    l.push_back(entry<JerkPointMass>("jerk-controlled point mass, LIPM at fixed height (2.36)-(2.39)"));
    l.push_back(entry<LipmWalking>("linear walking MPC of chapter 2: LIPM with the support foot as a state (2.36)-(2.63)"));
    l.push_back(entry<PointMass3d>("3D point mass with vertical contact forces (4.30)-(4.32)"));
    l.push_back(entry<ContactForceEdges>("3D point mass with contact-force-edge coefficients (4.9)-(4.11), (4.45)"));
    l.push_back(entry<ContactForceEdges2>("two feet at their own heights with contact-force-edge coefficients (4.23), (4.9)-(4.11)"));
    l.push_back(entry<PointMassAcceleration3d>("3D point mass with acceleration controls, feasibility by inequalities (4.46)-(4.49)"));
    l.push_back(entry<CartPole>("cart-pole swing-up benchmark"));
    add_chains(l, std::make_integer_sequence<int, 8>{});
    return l;
  }();
  return list;
}

const ShippedModel& find_shipped_model(std::string_view name) {
  std::string known;
  for (const ShippedModel& m : shipped_models()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw std::invalid_argument("unknown model '" + std::string(name) + "'; shipped models: " + known);
}

std::string generated_symbol(std::string_view model, std::string_view function) {
  return "stride_" + std::string(model) + "_" + std::string(function);
}

void write_generated_code(const ShippedModel& model, const std::string& dir) {
  const codegen::CSource code =
      codegen::emit_c(model.functions(), generated_symbol(model.name, ""), model.name);
  codegen::write_c_files(code, dir, model.name);
}

}  // namespace stride::models
