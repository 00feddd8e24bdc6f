#pragma once
// Where stride's resource files are — the plot scripts (tools/), data files (data/) and the
// shipped scenarios (scenarios/) — so that an installed stride, and a copy of its prefix, finds
// its own and not the source tree it was built from.
#include <filesystem>
#include <string>

namespace stride::platform {

/// The folder `name` ("tools", "data" or "scenarios") of the first of:
///   1. <the running program's folder>/../share/stride/<name>: an installed stride, wherever its
///      prefix now lies (a program of a user installed beside it too);
///   2. <the install prefix configured at build time>/share/stride/<name>;
///   3. <the source tree it was built from>/<name>: a build tree.
/// that exists; the last candidate if none does (its error then names a real place).
std::filesystem::path resource_folder(const std::string& name);

/// The share/stride folder that resource_folder uses, or the source tree; for `stride --version`.
std::filesystem::path resource_root();

}  // namespace stride::platform
