#include <stride/platform/resources.hpp>

#include <system_error>
#include <vector>

namespace stride::platform {

namespace {

namespace fs = std::filesystem;

// The candidate roots, in order (see the header).
std::vector<fs::path> roots() {
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back(program.parent_path().parent_path() / "share" / "stride");
  out.push_back(fs::path(STRIDE_INSTALL_PREFIX) / "share" / "stride");
  out.push_back(fs::path(STRIDE_SOURCE_DIR));
  return out;
}

}  // namespace

fs::path resource_folder(const std::string& name) {
  const std::vector<fs::path> candidates = roots();
  std::error_code ec;
  for (const fs::path& root : candidates)
    if (fs::is_directory(root / name, ec)) return root / name;
  return candidates.back() / name;
}

fs::path resource_root() { return resource_folder("tools").parent_path(); }

}  // namespace stride::platform
