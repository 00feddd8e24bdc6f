#include <stride/solvers/ipopt/qp_nlp.hpp>

#include <stdexcept>
#include <utility>

namespace stride::solvers {
namespace {

void check_size(const char* field, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols)
    throw std::invalid_argument(std::string("QpNlp: ") + field + " is " + std::to_string(rows) +
                                " × " + std::to_string(cols) + ", needs " +
                                std::to_string(want_rows) + " × " + std::to_string(want_cols));
}

}  // namespace

QpNlp::QpNlp(qp::QpProblem problem, std::string name)
    : problem_(std::move(problem)), name_(std::move(name)) {
  const Eigen::Index n = problem_.g.size(), m = problem_.lbA.size();
  check_size("H", problem_.H.rows(), problem_.H.cols(), n, n);
  check_size("lb", problem_.lb.size(), 1, n, 1);
  check_size("ub", problem_.ub.size(), 1, n, 1);
  check_size("ubA", problem_.ubA.size(), 1, m, 1);
  if (m > 0 || problem_.A.size() > 0) check_size("A", problem_.A.rows(), problem_.A.cols(), m, n);
  if (m == 0) problem_.A.resize(0, n);

  initial_guess_ = Eigen::VectorXd::Zero(n).cwiseMax(problem_.lb).cwiseMin(problem_.ub);
  for (int k = 0; k < m; ++k) {
    for (int j = 0; j < n; ++j) {
      jacobian_.rows.push_back(k);
      jacobian_.cols.push_back(j);
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) {
      hessian_.rows.push_back(i);
      hessian_.cols.push_back(j);
    }
  }
}

void QpNlp::set_initial_guess(const Eigen::VectorXd& x) {
  check_size("initial guess", x.size(), 1, problem_.n(), 1);
  initial_guess_ = x;
}

std::string QpNlp::name() const {
  return name_ + " (n = " + std::to_string(problem_.n()) + ", m = " + std::to_string(problem_.m()) +
         ")";
}

void QpNlp::variable_bounds(double* lower, double* upper) const {
  Eigen::Map<Eigen::VectorXd>(lower, problem_.n()) = problem_.lb;
  Eigen::Map<Eigen::VectorXd>(upper, problem_.n()) = problem_.ub;
}

void QpNlp::constraint_bounds(double* lower, double* upper) const {
  Eigen::Map<Eigen::VectorXd>(lower, problem_.m()) = problem_.lbA;
  Eigen::Map<Eigen::VectorXd>(upper, problem_.m()) = problem_.ubA;
}

void QpNlp::initial_guess(double* w) const {
  Eigen::Map<Eigen::VectorXd>(w, problem_.n()) = initial_guess_;
}

double QpNlp::objective(const double* w) {
  const Eigen::Map<const Eigen::VectorXd> x(w, problem_.n());
  return 0.5 * x.dot(problem_.H * x) + problem_.g.dot(x);
}

void QpNlp::objective_gradient(const double* w, double* gradient) {
  const Eigen::Map<const Eigen::VectorXd> x(w, problem_.n());
  Eigen::Map<Eigen::VectorXd>(gradient, problem_.n()).noalias() = problem_.H * x + problem_.g;
}

void QpNlp::constraints(const double* w, double* g) {
  const Eigen::Map<const Eigen::VectorXd> x(w, problem_.n());
  Eigen::Map<Eigen::VectorXd>(g, problem_.m()).noalias() = problem_.A * x;
}

void QpNlp::jacobian_values(const double*, double* values) {
  // Row-major order of the pattern: A's rows one after the other.
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values, problem_.m(), problem_.n()) = problem_.A;
}

void QpNlp::hessian_values(const double*, double sigma, const double*, double* values) {
  const int n = problem_.n();
  int e = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) values[e++] = sigma * problem_.H(i, j);
  }
}

void to_qp_multipliers(const NlpResult& result, Eigen::VectorXd& y_bounds,
                       Eigen::VectorXd& y_constraints) {
  y_bounds = result.z_lower - result.z_upper;
  y_constraints = -result.lambda;
}

}  // namespace stride::solvers
