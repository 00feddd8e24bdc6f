#include <stride/platform/build_info.hpp>

#include <ctime>

#include "platform/commit.hpp"  // generated at build time (CMakeLists.txt, write_commit.cmake)

namespace stride::platform {

const BuildInfo& build_info() {
  static const BuildInfo info{STRIDE_VERSION, kCommit, STRIDE_BUILD_TYPE, STRIDE_COMPILER, STRIDE_CXX_FLAGS};
  return info;
}

std::string version_line() {
  const BuildInfo& b = build_info();
  return "stride " + b.version + " (commit " + b.commit + ", " + b.build_type + ")";
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace stride::platform
