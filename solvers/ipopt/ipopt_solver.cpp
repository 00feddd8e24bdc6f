#include <stride/solvers/ipopt/ipopt_solver.hpp>
#include <stride/solvers/nlp_data.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include <Eigen/Core>

// Ipopt 3.11 (coinor-libipopt-dev): -I/usr/include/coin -DHAVE_CSTDDEF from pkg-config.
#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpJournalist.hpp>
#include <IpOptionsList.hpp>
#include <IpRegOptions.hpp>
#include <IpTNLP.hpp>

#include <stride/platform/stopwatch.hpp>

namespace stride::solvers {
namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kWarmStartOption = "warm_start_init_point";
constexpr const char* kHessianOption = "hessian_approximation";
constexpr std::size_t kMaxCapturedText = 4000;  // characters of Ipopt's error output kept

std::string value_text(const IpoptOptions::Value& value) {
  if (const int* i = std::get_if<int>(&value)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&value)) return number_text(*d);
  return "\"" + std::get<std::string>(value) + "\"";
}

// Collects what Ipopt prints at level J_ERROR or more urgent (invalid options, a linear solver
// that cannot be loaded, exceptions inside Ipopt), independently of print_level, so that the
// text can go into NlpResult::message.
class ErrorJournal final : public Ipopt::Journal {
 public:
  static constexpr const char* kName = "stride-errors";
  ErrorJournal() : Journal(kName, Ipopt::J_ERROR) { SetPrintLevel(Ipopt::J_DBG, Ipopt::J_NONE); }

  void clear() { text_.clear(); }
  const std::string& text() const { return text_; }

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    append(str);
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list args) override {
    char buffer[1024];
    std::vsnprintf(buffer, sizeof buffer, format, args);
    append(buffer);
  }
  void FlushBufferImpl() override {}

 private:
  void append(const char* str) {
    if (text_.size() < kMaxCapturedText)
      text_.append(str,
                   std::min(std::char_traits<char>::length(str), kMaxCapturedText - text_.size()));
  }
  std::string text_;
};

// The problem data read from the Nlp once per solve and checked before Ipopt sees it.
// The TNLP Ipopt calls: forwards to the Nlp, turns exceptions into failed evaluations (the first
// one is kept for the message) and keeps what finalize_solution hands back.
class NlpAdapter final : public Ipopt::TNLP {
 public:
  // Keeps its own copies: Ipopt holds on to the last TNLP after the solve (for ReOptimizeTNLP).
  NlpAdapter(ocp::Nlp& nlp, NlpData data, const NlpWarmStart* warm)
      : nlp_(nlp),
        data_(std::move(data)),
        warm_(warm ? std::optional<NlpWarmStart>(*warm) : std::nullopt) {}

  const NlpData& data() const { return data_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = data_.n;
    m = data_.m;
    nnz_jac_g = data_.jacobian->size();
    nnz_h_lag = data_.hessian ? data_.hessian->size() : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    std::copy_n(data_.w_lower.data(), n, x_l);
    std::copy_n(data_.w_upper.data(), n, x_u);
    std::copy_n(data_.g_lower.data(), m, g_l);
    std::copy_n(data_.g_upper.data(), m, g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) std::copy_n(warm_ ? warm_->w.data() : data_.w_start.data(), n, x);
    if ((init_z || init_lambda) && !warm_)
      return false;  // cannot happen: solve() sets warm_start_init_point
    if (init_z) {
      std::copy_n(warm_->z_lower.data(), n, z_L);
      std::copy_n(warm_->z_upper.data(), n, z_U);
    }
    if (init_lambda) std::copy_n(warm_->lambda.data(), m, lambda);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    return guarded("objective", [&] { obj_value = nlp_.objective(x); });
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad_f) override {
    return guarded("objective_gradient", [&] { nlp_.objective_gradient(x, grad_f); });
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    return guarded("constraints", [&] { nlp_.constraints(x, g); });
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele_jac, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      std::copy_n(data_.jacobian->rows.data(), nele_jac, iRow);
      std::copy_n(data_.jacobian->cols.data(), nele_jac, jCol);
      return true;
    }
    return guarded("jacobian_values", [&] { nlp_.jacobian_values(x, values); });
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index nele_hess, Index* iRow, Index* jCol, Number* values) override {
    if (!data_.hessian) return false;
    if (!values) {
      std::copy_n(data_.hessian->rows.data(), nele_hess, iRow);
      std::copy_n(data_.hessian->cols.data(), nele_hess, jCol);
      return true;
    }
    return guarded("hessian_values", [&] { nlp_.hessian_values(x, obj_factor, lambda, values); });
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    finalized = true;
    w = Eigen::Map<const Eigen::VectorXd>(x, n);
    z_lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    z_upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    this->lambda =
        m > 0 ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(lambda, m)) : Eigen::VectorXd(0);
    objective = obj_value;
    if (ip_data) iterations = ip_data->iter_count();
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    return true;
  }

  // The outcome, read by solve().
  bool finalized = false;
  Eigen::VectorXd w, z_lower, z_upper, lambda;
  double objective = kNaN;
  int iterations = 0;
  int evaluation_errors = 0;
  std::string first_error;  // "objective threw: <what>"

 private:
  template <class F>
  bool guarded(const char* evaluation, F&& f) noexcept {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      record(evaluation, e.what());
    } catch (...) {
      record(evaluation, "an exception not derived from std::exception");
    }
    return false;
  }
  void record(const char* evaluation, const char* what) noexcept {
    if (evaluation_errors++ == 0) {
      try {
        first_error = std::string(evaluation) + " threw: " + what;
      } catch (...) {
      }
    }
  }

  ocp::Nlp& nlp_;
  const NlpData data_;
  const std::optional<NlpWarmStart> warm_;
};

struct StatusInfo {
  SolveStatus status;
  const char* name;
  const char* message;
};

StatusInfo describe(Ipopt::ApplicationReturnStatus status) {
  using S = SolveStatus;
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return {S::Solved, "Solve_Succeeded", ""};
    case Ipopt::Solved_To_Acceptable_Level:
      return {S::SolvedAcceptable, "Solved_To_Acceptable_Level",
              "converged to Ipopt's acceptable_* tolerances only"};
    case Ipopt::Feasible_Point_Found:  // a square problem: any feasible point is its solution
      return {S::Solved, "Feasible_Point_Found", "feasible point of a square problem found"};
    case Ipopt::Infeasible_Problem_Detected:
      return {S::Infeasible, "Infeasible_Problem_Detected",
              "converged to a point of local infeasibility"};
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return {S::NumericalFailure, "Search_Direction_Becomes_Too_Small",
              "the search direction became too small"};
    case Ipopt::Diverging_Iterates:
      return {S::NumericalFailure, "Diverging_Iterates",
              "the iterates diverged (the problem may be unbounded)"};
    case Ipopt::User_Requested_Stop:
      return {S::UserStop, "User_Requested_Stop", "stopped on request"};
    case Ipopt::Maximum_Iterations_Exceeded:
      return {S::IterationLimit, "Maximum_Iterations_Exceeded",
              "reached the iteration limit (max_iter)"};
    case Ipopt::Maximum_CpuTime_Exceeded:
      return {S::TimeLimit, "Maximum_CpuTime_Exceeded",
              "reached the CPU time limit (max_cpu_time)"};
    case Ipopt::Restoration_Failed:
      return {S::NumericalFailure, "Restoration_Failed",
              "the feasibility restoration phase failed"};
    case Ipopt::Error_In_Step_Computation:
      return {S::NumericalFailure, "Error_In_Step_Computation",
              "the step computation failed (regularisation too large?)"};
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return {S::InvalidInput, "Not_Enough_Degrees_Of_Freedom",
              "more equality constraints than free variables"};
    case Ipopt::Invalid_Problem_Definition:
      return {S::InvalidInput, "Invalid_Problem_Definition",
              "Ipopt rejected the problem definition"};
    case Ipopt::Invalid_Option:
      return {S::InvalidInput, "Invalid_Option", "Ipopt rejected an option"};
    case Ipopt::Invalid_Number_Detected:
      return {S::EvaluationError, "Invalid_Number_Detected",
              "an evaluation failed or returned NaN/Inf and Ipopt could not recover"};
    case Ipopt::Unrecoverable_Exception:
      return {S::NumericalFailure, "Unrecoverable_Exception", "an exception inside Ipopt"};
    case Ipopt::NonIpopt_Exception_Thrown:  // the callbacks catch everything; kept for completeness
      return {S::EvaluationError, "NonIpopt_Exception_Thrown", "an exception from outside Ipopt"};
    case Ipopt::Insufficient_Memory:
      return {S::NumericalFailure, "Insufficient_Memory", "out of memory"};
    case Ipopt::Internal_Error:
      return {S::NumericalFailure, "Internal_Error", "Ipopt internal error"};
  }
  return {S::NumericalFailure, "unknown", "unknown Ipopt return status"};
}

std::string trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  std::size_t start = 0;
  while (start < text.size() && std::isspace(static_cast<unsigned char>(text[start]))) ++start;
  return text.substr(start);
}

std::string check_warm_start(const NlpWarmStart& warm, int n, int m) {
  const auto check = [](const char* field, const Eigen::VectorXd& v, int size,
                        const char* what) -> std::string {
    if (v.size() != size)
      return std::string("warm start: ") + field + " has " + std::to_string(v.size()) +
             " entries, the Nlp has " + std::to_string(size) + " " + what;
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v(i)))
        return std::string("warm start: ") + field + "[" + std::to_string(i) +
               "] = " + number_text(v(i)) + " is not finite";
    }
    return {};
  };
  for (std::string e :
       {check("w", warm.w, n, "variables"), check("lambda", warm.lambda, m, "constraints"),
        check("z_lower", warm.z_lower, n, "variables"),
        check("z_upper", warm.z_upper, n, "variables")}) {
    if (!e.empty()) return e;
  }
  return {};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// IpoptOptions

IpoptOptions::IpoptOptions() {
  set("print_level", 0);
  set("sb", "yes");
  set("tol", 1e-8);
}

namespace {
IpoptOptions& set_value(IpoptOptions& o, std::string_view name, IpoptOptions::Value value) {
  for (auto& entry : o.entries) {
    if (entry.name == name) {
      entry.value = std::move(value);
      return o;
    }
  }
  o.entries.push_back({std::string(name), std::move(value)});
  return o;
}
}  // namespace

IpoptOptions& IpoptOptions::set(std::string_view name, int value) {
  return set_value(*this, name, value);
}
IpoptOptions& IpoptOptions::set(std::string_view name, double value) {
  return set_value(*this, name, value);
}
IpoptOptions& IpoptOptions::set(std::string_view name, std::string value) {
  return set_value(*this, name, std::move(value));
}

const IpoptOptions::Value* IpoptOptions::find(std::string_view name) const {
  const Value* found = nullptr;
  for (const auto& entry : entries) {
    if (entry.name == name) found = &entry.value;  // the last one, as Ipopt would see it
  }
  return found;
}

bool IpoptOptions::erase(std::string_view name) {
  const auto before = entries.size();
  std::erase_if(entries, [&](const Entry& e) { return e.name == name; });
  return entries.size() != before;
}

SolveStatus ipopt_status(int application_return_status, std::string* name) {
  const StatusInfo info = describe(static_cast<Ipopt::ApplicationReturnStatus>(application_return_status));
  if (name) *name = info.name;
  return info.status;
}

// ---------------------------------------------------------------------------------------------
// IpoptSolver

struct IpoptSolver::Application {
  Application() : app(IpoptApplicationFactory()), errors(new ErrorJournal) { attach_errors(); }

  // (Again after a solve with suppress_all_output yes, which deletes all journals.)
  void attach_errors() {
    if (Ipopt::IsNull(app->Jnlst()->GetJournal(ErrorJournal::kName)))
      app->Jnlst()->AddJournal(errors);
  }

  // Clears Ipopt's option list and sets `options` plus stride's own; "" or why not.
  std::string apply(const IpoptOptions& options, bool nlp_has_hessian, bool warm_start) {
    Ipopt::OptionsList& list = *app->Options();
    list.clear();
    // Quiet while setting options (Initialize sets the console to print_level): the errors
    // journal collects Ipopt's complaints for the message instead.
    if (Ipopt::SmartPtr<Ipopt::Journal> console = app->Jnlst()->GetJournal("console");
        Ipopt::IsValid(console))
      console->SetAllPrintLevels(Ipopt::J_NONE);
    Ipopt::SmartPtr<Ipopt::RegisteredOptions> registered = app->RegOptions();
    for (const auto& [name, value] : options.entries) {
      if (name == kWarmStartOption)
        return std::string("option ") + kWarmStartOption +
               " is set by IpoptSolver::solve from its warm-start argument; do not set it";
      Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = registered->GetOption(name);
      if (Ipopt::IsNull(option)) return "unknown Ipopt option \"" + name + "\"";
      bool accepted = false;
      const char* expected = "";
      switch (option->Type()) {
        case Ipopt::OT_Number:
          expected = "a real number in its documented range";
          if (const double* d = std::get_if<double>(&value)) {
            accepted = !std::isnan(*d) && list.SetNumericValue(name, *d);
          } else if (const int* i = std::get_if<int>(&value)) {
            accepted = list.SetNumericValue(name, static_cast<Number>(*i));
          } else {
            return "Ipopt option \"" + name + "\" takes a real number, not the string " +
                   value_text(value);
          }
          break;
        case Ipopt::OT_Integer:
          expected = "an integer in its documented range";
          if (const int* i = std::get_if<int>(&value)) {
            accepted = list.SetIntegerValue(name, *i);
          } else {
            return "Ipopt option \"" + name + "\" takes an integer, not " +
                   (std::holds_alternative<double>(value) ? "the real number " : "the string ") +
                   value_text(value);
          }
          break;
        case Ipopt::OT_String:
          expected = "one of its documented settings";
          if (const std::string* s = std::get_if<std::string>(&value)) {
            accepted = list.SetStringValue(name, *s);
          } else {
            return "Ipopt option \"" + name + "\" takes a string, not the number " +
                   value_text(value);
          }
          break;
        case Ipopt::OT_Unknown:
          return "Ipopt option \"" + name + "\" has an unknown type";
      }
      if (!accepted) {
        std::string why = trimmed(errors->text());
        return "Ipopt rejected the value " + value_text(value) + " of option \"" + name +
               "\" (expects " + expected + ")" + (why.empty() ? "" : ": " + why);
      }
    }
    if (const IpoptOptions::Value* hessian = options.find(kHessianOption)) {
      if (!nlp_has_hessian && std::holds_alternative<std::string>(*hessian) &&
          std::get<std::string>(*hessian) == "exact")
        return std::string("option ") + kHessianOption +
               " = \"exact\", but the Nlp has no exact Hessian (has_hessian() is false)";
    } else if (!nlp_has_hessian) {
      list.SetStringValue(kHessianOption, "limited-memory");
    }
    list.SetStringValue(kWarmStartOption, warm_start ? "yes" : "no");
    return {};
  }

  bool exact_hessian() const {
    std::string value;
    app->Options()->GetStringValue(kHessianOption, value, "");
    return value == "exact";
  }

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<ErrorJournal> errors;
};

IpoptSolver::IpoptSolver(IpoptOptions options)
    : options_(std::move(options)), application_(std::make_unique<Application>()) {}
IpoptSolver::~IpoptSolver() = default;
IpoptSolver::IpoptSolver(IpoptSolver&&) noexcept = default;
IpoptSolver& IpoptSolver::operator=(IpoptSolver&&) noexcept = default;

std::string IpoptSolver::check_options(const IpoptOptions& options, bool nlp_has_hessian) {
  Application application;
  return application.apply(options, nlp_has_hessian, /*warm_start=*/false);
}

void IpoptSolver::set_options(IpoptOptions options) {
  options_ = std::move(options);
  // A fresh application: journals opened for one set of options (output_file) do not outlive it.
  application_ = std::make_unique<Application>();
}

NlpResult IpoptSolver::solve(ocp::Nlp& nlp, const NlpWarmStart* warm) {
  const platform::Stopwatch stopwatch;
  NlpResult result;
  result.primal_infeasibility = result.dual_infeasibility = result.kkt_inf = kNaN;
  const auto finish = [&]() -> NlpResult {
    result.time_ms = stopwatch.elapsed_ms();
    result.compile_ms = stopwatch.compile_ms();
    return std::move(result);
  };
  std::string prefix = "Ipopt";
  const auto invalid = [&](std::string why, const char* solver_status = "") {
    result.status = SolveStatus::InvalidInput;
    result.solver_status = solver_status;
    result.message = prefix + ": " + std::move(why);
    return finish();
  };

  NlpData data;
  try {
    prefix = "Ipopt on " + nlp.name();
    if (std::string why = read_nlp_data(nlp, data); !why.empty()) return invalid(why);
    result.w.setZero(data.n);
    result.z_lower.setZero(data.n);
    result.z_upper.setZero(data.n);
    result.lambda.setZero(data.m);
  } catch (const std::exception& e) {
    return invalid(std::string("reading the problem data threw: ") + e.what());
  }

  if (warm) {
    if (std::string e = check_warm_start(*warm, data.n, data.m); !e.empty()) return invalid(e);
  }
  Application& application = *application_;
  application.attach_errors();
  application.errors->clear();
  if (std::string e = application.apply(options_, nlp.has_hessian(), warm != nullptr); !e.empty())
    return invalid(e, "Invalid_Option");
  if (application.exact_hessian()) data.hessian = &nlp.hessian_pattern();
  if (std::string e = check_nlp_data(data); !e.empty())
    return invalid(e);

  Ipopt::ApplicationReturnStatus status = application.app->Initialize("");  // "": read no ipopt.opt
  Ipopt::SmartPtr<NlpAdapter> adapter = new NlpAdapter(nlp, std::move(data), warm);
  if (status == Ipopt::Solve_Succeeded) status = application.app->OptimizeTNLP(adapter);

  const StatusInfo info = describe(status);
  result.status = info.status;
  result.solver_status = info.name;
  result.iterations = adapter->iterations;
  if (adapter->finalized) {
    result.w = adapter->w;
    result.z_lower = adapter->z_lower;
    result.z_upper = adapter->z_upper;
    result.lambda = adapter->lambda;
    result.objective = adapter->objective;
    compute_kkt_residuals(nlp, adapter->data(), result);
  }
  if (result.status != SolveStatus::Solved) {
    std::string message = prefix + ": " + info.message + " (" + info.name + ")";
    if (!adapter->first_error.empty())
      message += "; " + std::to_string(adapter->evaluation_errors) + " failed evaluation" +
                 (adapter->evaluation_errors == 1 ? "" : "s") +
                 ", the first: " + adapter->first_error;
    if (std::string why = trimmed(application.errors->text()); !why.empty())
      message += "; Ipopt said: " + why;
    result.message = std::move(message);
  }
  return finish();
}

}  // namespace stride::solvers
