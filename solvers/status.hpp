#pragma once
// The outcome of an NLP solve, the same for every solver (Ipopt, SQP, RTI), so that callers
// and summary.json need not know which one ran. The solver's own status text is kept beside
// it (NlpResult::solver_status).
#include <string_view>

namespace stride::solvers {

enum class SolveStatus {
  Solved,             // KKT conditions met to the requested tolerances
  SolvedAcceptable,   // met only to the solver's relaxed ("acceptable") tolerances
  IterationLimit,     // stopped at the iteration limit (RTI: by design after max_iterations)
  TimeLimit,          // stopped at the CPU/wall time limit
  Infeasible,         // the constraints were found (locally) infeasible
  EvaluationError,    // a function evaluation failed (NaN, integrator failure) and could not recover
  InvalidInput,       // bad problem data or options, detected before iterating
  NumericalFailure,   // step computation / restoration / QP failed
  UserStop,           // stopped by a callback
};

/// "solved", "solved_acceptable", "iteration_limit", …: the spelling of summary.json.
constexpr std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::Solved: return "solved";
    case SolveStatus::SolvedAcceptable: return "solved_acceptable";
    case SolveStatus::IterationLimit: return "iteration_limit";
    case SolveStatus::TimeLimit: return "time_limit";
    case SolveStatus::Infeasible: return "infeasible";
    case SolveStatus::EvaluationError: return "evaluation_error";
    case SolveStatus::InvalidInput: return "invalid_input";
    case SolveStatus::NumericalFailure: return "numerical_failure";
    case SolveStatus::UserStop: return "user_stop";
  }
  return "unknown";
}

/// Solved or SolvedAcceptable.
constexpr bool succeeded(SolveStatus status) {
  return status == SolveStatus::Solved || status == SolveStatus::SolvedAcceptable;
}

}  // namespace stride::solvers
