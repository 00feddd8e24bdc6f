#include <stride/bench/runner.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

namespace stride::bench {

namespace {

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool any_match(const std::vector<std::string>& patterns, const std::string& name) {
  return patterns.empty() ||
         std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) { return matches_pattern(p, name); });
}

// Every pattern must select something among `names`.
void check_patterns(const std::string& option, const std::vector<std::string>& patterns, const std::set<std::string>& names) {
  for (const std::string& p : patterns)
    if (std::none_of(names.begin(), names.end(), [&](const std::string& n) { return matches_pattern(p, n); }))
      throw std::invalid_argument(option + " '" + p + "' matches none of the selected suites' " + option.substr(2) +
                                  ": " + joined(names));
}

}  // namespace

bool matches_pattern(const std::string& pattern, const std::string& text) {
  // Iterative glob with backtracking to the last '*'.
  std::size_t p = 0, t = 0, star = std::string::npos, resume = 0;
  while (t < text.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      resume = t;
    } else if (p < pattern.size() && pattern[p] == text[t]) {
      ++p;
      ++t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::vector<CellPlan> plan_cells(const Selection& selection, const SuiteOptions& options) {
  std::set<std::string> known;
  for (const Suite& s : suites()) known.insert(s.name);
  for (const std::string& n : selection.suites)
    if (n != "all" && !known.count(n)) throw std::invalid_argument("--suite '" + n + "' is not one of: " + joined(known) + ", all");
  std::vector<std::string> names = selection.suites;
  if (names.empty() || std::find(names.begin(), names.end(), "all") != names.end()) {
    names.clear();
    for (const Suite& s : suites()) names.push_back(s.name);
  }
  std::vector<CellPlan> all;
  for (const Suite& suite : suites()) {
    if (std::find(names.begin(), names.end(), suite.name) == names.end()) continue;
    for (CellPlan& plan : suite.plan(options)) all.push_back(std::move(plan));
  }
  std::set<std::string> problems, solvers;
  for (const CellPlan& p : all) {
    problems.insert(p.cell.problem);
    solvers.insert(p.cell.solver);
  }
  check_patterns("--problems", selection.problems, problems);
  check_patterns("--solvers", selection.solvers, solvers);
  std::set<std::string> wanted, baselines;
  for (const CellPlan& p : all)
    if (any_match(selection.problems, p.cell.problem) && any_match(selection.solvers, p.cell.solver)) {
      wanted.insert(p.cell.id());
      if (!p.cell.baseline.empty()) baselines.insert(p.cell.baseline);
    }
  if (wanted.empty())
    throw std::invalid_argument("no cell has one of the --problems and one of the --solvers (see stride bench --list)");
  std::vector<CellPlan> selected;
  for (CellPlan& p : all)
    if (wanted.count(p.cell.id()) || baselines.count(p.cell.id())) selected.push_back(std::move(p));
  return selected;
}

std::vector<Cell> run_cells(std::vector<CellPlan>& plans, const CellProgress& progress) {
  std::vector<Cell> cells;
  const int total = static_cast<int>(plans.size());
  for (int i = 0; i < total; ++i) {
    CellPlan& plan = plans[static_cast<std::size_t>(i)];
    if (progress) progress(i, total, plan.cell);
    Cell cell = plan.cell;
    try {
      plan.measure(cell);
    } catch (const std::exception& e) {
      cell.status = "error";
      cell.message = e.what();
    }
    plan.measure = nullptr;  // frees what the measurement captured
    cells.push_back(std::move(cell));
  }
  if (progress && total > 0) progress(total, total, cells.back());
  std::map<std::string, double> medians;
  for (const Cell& c : cells)
    if (c.time_us.count > 0 && c.status == "solved") medians[c.id()] = c.time_us.median;
  for (Cell& c : cells) {
    const auto base = medians.find(c.baseline);
    if (base != medians.end() && base->second > 0 && c.time_us.count > 0) c.ratio = c.time_us.median / base->second;
  }
  return cells;
}

}  // namespace stride::bench
