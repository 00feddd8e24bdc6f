#pragma once
// The suites' planners, one file each (bench/*_suite.cpp); suites() (cell.hpp) lists them.
#include <vector>

#include <stride/bench/cell.hpp>

namespace stride::bench {

std::vector<CellPlan> plan_qp_suite(const SuiteOptions& options);
std::vector<CellPlan> plan_integrators_suite(const SuiteOptions& options);
std::vector<CellPlan> plan_ocp_suite(const SuiteOptions& options);
std::vector<CellPlan> plan_nmpc_suite(const SuiteOptions& options);
std::vector<CellPlan> plan_walking_suite(const SuiteOptions& options);
std::vector<CellPlan> plan_codegen_suite(const SuiteOptions& options);

}  // namespace stride::bench
