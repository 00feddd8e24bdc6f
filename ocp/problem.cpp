#include <stride/ocp/problem.hpp>

#include <charconv>
#include <cmath>

#include <stride/ocp/format_number.hpp>

namespace stride::ocp::detail {

namespace {


// "what", "what[3]", "what of stage 2" or "what[3] of stage 2".
std::string where(std::string_view what, int stage, Eigen::Index index = -1) {
  std::string s(what);
  // Appended piecewise: "[" + std::to_string(...) trips a GCC 12 -Wrestrict false positive.
  if (index >= 0) s.append("[").append(std::to_string(index)).append("]");
  if (stage >= 0) s.append(" of stage ").append(std::to_string(stage));
  return s;
}

}  // namespace

void ProblemChecks::fail(const std::string& message) const {
  throw ProblemError("ocp::Problem(" + std::string(model_name_) + "): " + message);
}

void ProblemChecks::horizon(int n) const {
  if (n < 1) fail("horizon N = " + std::to_string(n) + ", needs N >= 1");
}

void ProblemChecks::size(std::string_view what, int stage, Eigen::Index given,
                         std::string_view needs, Eigen::Index expected,
                         std::string_view unit) const {
  if (given == expected) return;
  fail(where(what, stage) + " has " + std::to_string(given) + " " + std::string(unit) + ", " +
       std::string(needs) + " = " + std::to_string(expected));
}

void ProblemChecks::stage_index(std::string_view what, int stage, int last_stage) const {
  if (stage >= 0 && stage <= last_stage) return;
  fail(std::string(what) + ": stage " + std::to_string(stage) + " is out of range 0.." +
       std::to_string(last_stage));
}

void ProblemChecks::finite(std::string_view what, int stage,
                           const Eigen::Ref<const Eigen::VectorXd>& v) const {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i))) fail(where(what, stage, i) + " is " + format_number(v(i)));
}

void ProblemChecks::weights(std::string_view what, int stage,
                            const Eigen::Ref<const Eigen::VectorXd>& w) const {
  for (Eigen::Index i = 0; i < w.size(); ++i)
    if (!(std::isfinite(w(i)) && w(i) >= 0.0))
      fail(where(what, stage, i) + " is " + format_number(w(i)) +
           ", a weight must be finite and >= 0");
}

void ProblemChecks::durations(const Eigen::Ref<const Eigen::VectorXd>& durations) const {
  for (Eigen::Index k = 0; k < durations.size(); ++k)
    if (!(std::isfinite(durations(k)) && durations(k) > 0.0))
      fail(where("durations", -1, k) + " is " + format_number(durations(k)) +
           ", a sample duration must be finite and > 0");
}

void ProblemChecks::bounds(std::string_view what, int stage,
                           const Eigen::Ref<const Eigen::VectorXd>& lower,
                           const Eigen::Ref<const Eigen::VectorXd>& upper) const {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const double lo = lower(i), up = upper(i);
    auto at = [&] { return where(what, stage, i) + ": "; };
    if (std::isnan(lo) || lo == kInfinity) fail(at() + "lower bound is " + format_number(lo));
    if (std::isnan(up) || up == -kInfinity) fail(at() + "upper bound is " + format_number(up));
    if (lo > up)
      fail(at() + "lower bound " + format_number(lo) + " > upper bound " + format_number(up));
  }
}

}  // namespace stride::ocp::detail
