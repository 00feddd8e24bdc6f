#include <stride/catalogue/standard_problems.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <stride/integrators/factory.hpp>
#include <stride/models/cart_pole.hpp>
#include <stride/models/hanging_chain.hpp>
#include <stride/platform/resources.hpp>

namespace stride::catalogue {

namespace {

std::string resolve_data_dir(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("STRIDE_DATA_DIR"); env && *env) return env;
  return platform::resource_folder("data").string();
}

integrators::IntegratorOptions integrator_options(const StandardProblemOptions& o, int substeps) {
  integrators::IntegratorOptions io;
  io.erk.table = integrators::ButcherTable::rk4();
  io.erk.substeps = substeps;
  io.erk.backend = o.backend;
  io.cvodes_backend = o.backend;
  return io;
}

StandardProblem cart_pole(const StandardProblemOptions& o) {
  const models::CartPole model;
  ocp::Problem<models::CartPole> problem(model, 20, 1.0 / 20);
  problem.set_initial_state((Eigen::VectorXd(4) << 0.0, std::numbers::pi, 0.0, 0.0).finished());
  StandardProblem p;
  p.name = "cart_pole";
  p.sample_time = 0.05;
  std::shared_ptr<integrators::Integrator> integrator = integrators::make_integrator(o.integrator, model, integrator_options(o, 1));
  p.nlp = transcription::make_multiple_shooting(problem, integrator, o.backend);
  p.plant = integrators::make_integrator("erk", model, integrator_options(o, 10));
  return p;
}

template <int NMF>
StandardProblem chain(const StandardProblemOptions& o) {
  using Chain = models::HangingChain<NMF>;
  const Chain model;
  const ChainData data = chain_data(NMF, o.data_dir);
  constexpr int N = 15;
  ocp::Problem<Chain> problem(model, N, 0.25);
  problem.set_initial_state(data.x_init);
  problem.fill_parameters(data.x_ref);
  // The wall holds at stages 1..N−1 only.
  const Eigen::VectorXd free = Eigen::VectorXd::Constant(Chain::nx, ocp::kInfinity);
  problem.set_state_bounds(0, -free, free);
  problem.set_state_bounds(N, -free, free);
  StandardProblem p;
  p.name = std::string(Chain::name);
  p.sample_time = 0.25;
  p.x_ref = data.x_ref;
  std::shared_ptr<integrators::Integrator> integrator = integrators::make_integrator(o.integrator, model, integrator_options(o, 2));
  p.nlp = transcription::make_multiple_shooting(problem, integrator, o.backend);
  p.nlp->set_initial_guess(p.nlp->constant_guess(data.x_ref, Eigen::VectorXd::Zero(3)));
  p.plant = integrators::make_integrator("erk", model, integrator_options(o, 10));
  return p;
}

template <int... NMF>
StandardProblem chain_by_masses(int masses, const StandardProblemOptions& o, std::integer_sequence<int, NMF...>) {
  StandardProblem p;
  ((masses == NMF + 1 ? (void)(p = chain<NMF + 1>(o)) : (void)0), ...);
  return p;
}

struct RegisteredProblem {
  StandardProblemInfo info;
  ProblemFactory make;
};

std::vector<RegisteredProblem>& registered_problems() {
  static std::vector<RegisteredProblem> list;
  return list;
}

const std::vector<StandardProblemInfo>& shipped_problems() {
  static const std::vector<StandardProblemInfo> list = [] {
    std::vector<StandardProblemInfo> l = {
        {"cart_pole", "cart-pole swing-up, N = 20 over 1 s, |F| <= 80 N, x0 = (0, pi, 0, 0)"}};
    for (int n = 1; n <= 8; ++n)
      l.push_back({"hanging_chain_" + std::to_string(n),
                   "acados' hanging chain, " + std::to_string(n) + " free mass" + (n > 1 ? "es" : "") +
                       " (nx = " + std::to_string(6 * n) + "), N = 15, Ts = 0.25 s, wall y >= -0.01"});
    return l;
  }();
  return list;
}

}  // namespace

std::vector<StandardProblemInfo> standard_problems() {
  std::vector<StandardProblemInfo> all = shipped_problems();
  for (const RegisteredProblem& r : registered_problems()) all.push_back(r.info);
  return all;
}

void register_problem(StandardProblemInfo info, ProblemFactory make) {
  if (info.name.empty()) throw std::invalid_argument("register_problem: a problem needs a name");
  if (!make) throw std::invalid_argument("register_problem: problem '" + info.name + "' has no factory");
  for (const StandardProblemInfo& known : standard_problems())
    if (known.name == info.name) throw std::invalid_argument("register_problem: a problem named '" + info.name + "' is already known");
  registered_problems().push_back({std::move(info), std::move(make)});
}

ChainData chain_data(int masses, const std::string& data_dir) {
  const std::string path = resolve_data_dir(data_dir) + "/chain_acados.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + " (set STRIDE_DATA_DIR to the folder holding chain_acados.json)");
  nlohmann::json j;
  try {
    in >> j;
    const nlohmann::json& points = j.at("points").at(std::to_string(masses));
    ChainData d{Eigen::VectorXd::Zero(6 * masses), Eigen::VectorXd::Zero(6 * masses)};
    const char* fields[2] = {"x_init", "x_ref"};
    Eigen::VectorXd* targets[2] = {&d.x_init, &d.x_ref};
    for (int f = 0; f < 2; ++f) {
      const nlohmann::json& list = points.at(fields[f]);
      if (!list.is_array() || static_cast<int>(list.size()) != masses)
        throw std::runtime_error(std::string(fields[f]) + " of " + std::to_string(masses) + " masses needs " +
                                 std::to_string(masses) + " points");
      for (int i = 0; i < masses; ++i)
        for (int c = 0; c < 3; ++c) (*targets[f])(6 * i + c) = list.at(static_cast<std::size_t>(i)).at(static_cast<std::size_t>(c)).get<double>();
    }
    return d;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

StandardProblem make_standard_problem(std::string_view name, const StandardProblemOptions& options) {
  StandardProblem p;
  if (name == "cart_pole") {
    p = cart_pole(options);
  } else if (name.starts_with("hanging_chain_") && name.size() == 15 && name[14] >= '1' && name[14] <= '8') {
    p = chain_by_masses(name[14] - '0', options, std::make_integer_sequence<int, 8>{});
  } else {
    const auto registered = std::find_if(registered_problems().begin(), registered_problems().end(),
                                         [&](const RegisteredProblem& r) { return r.info.name == name; });
    if (registered == registered_problems().end()) {
      std::string known;
      for (const StandardProblemInfo& info : standard_problems()) known += (known.empty() ? "" : ", ") + info.name;
      throw std::invalid_argument("unknown problem '" + std::string(name) + "'; known: " + known);
    }
    p = registered->make(options);
    if (!p.nlp) throw std::runtime_error("problem '" + std::string(name) + "': its factory returned no NLP");
    p.name = registered->info.name;
  }
  for (const StandardProblemInfo& info : standard_problems())
    if (info.name == p.name) p.description = info.description;
  return p;
}

}  // namespace stride::catalogue
