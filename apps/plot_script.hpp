#pragma once
// The plots of a run: tools/SCRIPT DIR run with /usr/bin/python3 (it sees Debian's matplotlib; the
// python3 on PATH may not; STRIDE_PYTHON overrides), no shell in between.
#include <filesystem>
#include <string>
#include <vector>

namespace stride::apps {

/// Removes `plots` from DIR first, so that only files the script wrote now are announced. False,
/// with a message on stderr starting with `label`, if the script failed or did not write one.
bool plot_with_script(const std::string& label, const std::string& script, const std::filesystem::path& dir,
                      const std::vector<std::string>& plots);

}  // namespace stride::apps
