#include <stride/catalogue/registry.hpp>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <stride/codegen/c_emitter.hpp>

namespace stride::catalogue {

namespace {

template <int... NMF>
void add_chains(std::vector<ModelEntry>& list, std::integer_sequence<int, NMF...>) {
  (list.push_back(model_entry<models::HangingChain<NMF + 1>>(
       "hanging chain of masses (acados/ACADO NMPC benchmark), " + std::to_string(NMF + 1) +
       " point(s) with states, the last one actuated")),
   ...);
}

std::vector<ModelEntry>& registered_models() {
  static std::vector<ModelEntry> list;
  return list;
}

bool is_c_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

}  // namespace

const std::vector<ModelEntry>& shipped_models() {
  static const std::vector<ModelEntry> list = [] {
    using namespace models;
    std::vector<ModelEntry> l;
    l.push_back(model_entry<JerkPointMass>("jerk-controlled point mass, LIPM at fixed height (2.36)-(2.39)"));
    l.push_back(model_entry<LipmWalking>("linear walking MPC of chapter 2: LIPM with the support foot as a state (2.36)-(2.63)"));
    l.push_back(model_entry<PointMass3d>("3D point mass with vertical contact forces (4.30)-(4.32)"));
    l.push_back(model_entry<ContactForceEdges>("3D point mass with contact-force-edge coefficients (4.9)-(4.11), (4.45)"));
    l.push_back(model_entry<ContactForceEdges2>("two feet at their own heights with contact-force-edge coefficients (4.23), (4.9)-(4.11)"));
    l.push_back(model_entry<MultiParticle>("waist and two leg particles (known motion) with contact-force-edge coefficients, (4.1)-(4.2) summed over particles (4.2.1)"));
    l.push_back(model_entry<MultiParticle2>("the multi-particle model (4.2.1) on two feet at their own heights"));
    l.push_back(model_entry<PointMassAcceleration3d>("3D point mass with acceleration controls, feasibility by inequalities (4.46)-(4.49)"));
    l.push_back(model_entry<CartPole>("cart-pole swing-up benchmark"));
    add_chains(l, std::make_integer_sequence<int, 8>{});
    return l;
  }();
  return list;
}

void register_model(ModelEntry model) {
  if (!is_c_identifier(model.name))
    throw std::invalid_argument("register_model: the name '" + model.name +
                                "' is not a C identifier (letters, digits, '_'; it names the generated symbols)");
  for (const ModelEntry* m : all_models())
    if (m->name == model.name) throw std::invalid_argument("register_model: a model named '" + model.name + "' is already in the catalogue");
  if (!model.functions) throw std::invalid_argument("register_model: model '" + model.name + "' has no functions");
  registered_models().push_back(std::move(model));
}

std::vector<const ModelEntry*> all_models() {
  std::vector<const ModelEntry*> all;
  for (const ModelEntry& m : shipped_models()) all.push_back(&m);
  for (const ModelEntry& m : registered_models()) all.push_back(&m);
  return all;
}

const ModelEntry& find_model(std::string_view name) {
  std::string known;
  for (const ModelEntry* m : all_models()) {
    if (m->name == name) return *m;
    known += (known.empty() ? "" : ", ") + m->name;
  }
  throw std::invalid_argument("unknown model '" + std::string(name) + "'; known models: " + known);
}

std::string generated_symbol(std::string_view model, std::string_view function) {
  return "stride_" + std::string(model) + "_" + std::string(function);
}

void write_generated_code(const ModelEntry& model, const std::filesystem::path& dir, bool with_table,
                          const ErkCode* erk) {
  codegen::CEmitOptions options;
  if (with_table) options.table_symbol = generated_symbol(model.name, "functions");
  options.table_prefix = model.name + "/";
  std::vector<codegen::Function> functions = model.functions();
  if (erk) {
    if (!model.integrator_functions)
      throw std::invalid_argument("model '" + model.name + "' has no integrator functions (make its entry with model_entry<M>)");
    if (erk->substeps < 1)
      throw std::invalid_argument("ERK substeps = " + std::to_string(erk->substeps) + ", needs >= 1");
    for (codegen::Function& f : model.integrator_functions(integrators::ButcherTable::by_name(erk->table), erk->substeps))
      functions.push_back(std::move(f));
  }
  const codegen::CSource code = codegen::emit_c(functions, generated_symbol(model.name, ""), model.name, options);
  codegen::write_c_files(code, dir, model.name);
}

}  // namespace stride::catalogue
