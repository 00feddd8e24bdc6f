#pragma once
// The build's identity in a summary.json: "stride": {version, commit, build_type} and "date".
#include <nlohmann/json.hpp>

#include <stride/platform/build_info.hpp>

namespace stride::platform {

inline void record_build(nlohmann::json& summary) {
  const BuildInfo& b = build_info();
  summary["stride"] = {{"version", b.version}, {"commit", b.commit}, {"build_type", b.build_type}};
  summary["date"] = utc_timestamp();
}

}  // namespace stride::platform
