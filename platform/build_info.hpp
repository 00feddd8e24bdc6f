#pragma once
// What this build of stride is, for `stride --version` and every summary.json: the semantic
// version (CMakeLists.txt's project version), the git commit it was built from ("unknown" outside
// a git checkout; "-dirty" when the work tree had changes), the CMake build type, and the
// compiler and flags (for benchmark results, bench/results.hpp).
#include <string>

namespace stride::platform {

struct BuildInfo {
  std::string version;     // e.g. "0.1.0"
  std::string commit;      // short hash, e.g. "0372bdc" or "0372bdc-dirty", or "unknown"
  std::string build_type;  // Release, Debug, RelWithDebInfo, …
  std::string compiler;    // e.g. "GNU 12.2.0"
  std::string flags;       // the C++ flags of the build type, e.g. "-O3 -DNDEBUG -Wall -Wextra"
};

const BuildInfo& build_info();

/// "stride 0.1.0 (commit 0372bdc, Release)".
std::string version_line();

/// The current time in UTC, ISO 8601 to the second: "2026-12-16T17:33:16Z".
std::string utc_timestamp();

}  // namespace stride::platform
