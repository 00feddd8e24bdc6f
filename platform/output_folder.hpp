#pragma once
// An output folder checked before a long run starts rather than after it.
#include <filesystem>

namespace stride::platform {

/// Creates `dir` (with its parents) if missing and checks that a file can be created in it (a
/// probe file, removed again). Throws std::runtime_error "cannot write to output folder DIR: …"
/// naming the reason (not a folder, permission denied, read-only file system, …).
void prepare_output_folder(const std::filesystem::path& dir);

}  // namespace stride::platform
