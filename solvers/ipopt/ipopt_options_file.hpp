#pragma once
// Ipopt options from YAML: a mapping of option names to values,
//
//   tol: 1.0e-10          # a real option
//   max_iter: 200         # an integer option
//   mu_strategy: adaptive # a string option ("200", quoted, is a string as well)
//
// read into IpoptOptions (ipopt_solver.hpp), which replaces values set before. Whether a name is
// an Ipopt option and the value's type fits it, Ipopt decides at solve time (InvalidInput naming
// the option).
#include <filesystem>
#include <string>
#include <string_view>

#include <stride/solvers/ipopt/ipopt_solver.hpp>

namespace stride::solvers {

/// Reads `file` into `options`. Throws std::invalid_argument "FILE:LINE:COLUMN: NAME: …" (or
/// "FILE: …") for a file that cannot be read or parsed, is not a mapping, or has a nested,
/// empty or repeated entry.
void read_ipopt_options(const std::filesystem::path& file, IpoptOptions& options);

/// The same for YAML text; `source` names it in messages.
void parse_ipopt_options(std::string_view yaml, const std::string& source, IpoptOptions& options);

}  // namespace stride::solvers
