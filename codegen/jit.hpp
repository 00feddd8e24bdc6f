#pragma once
// The JIT: emit C, compile it with the system C compiler into a shared object, load it.
// Shared objects are cached by a hash of the emitted source and the compiler command, so a
// graph compiled once is loaded, not recompiled, by later runs.
#include <filesystem>
#include <string>
#include <vector>

#include "codegen/compiled_function.hpp"
#include "codegen/function.hpp"

namespace stride::codegen {

struct JitOptions {
  /// C compiler; empty: $STRIDE_JIT_CC, else the compiler stride was configured with, else cc.
  std::string compiler;
  std::string flags = "-O2";
  /// Cache folder; empty: $STRIDE_JIT_CACHE, else $XDG_CACHE_HOME/stride/jit, else
  /// ~/.cache/stride/jit.
  std::filesystem::path cache_dir;
};

struct JitResult {
  std::vector<CompiledFunction> functions;  // in the order given
  std::filesystem::path library;            // the shared object
  bool from_cache = false;                  // loaded without compiling
};

/// Compiles `functions` (distinct names) into one shared object. Throws std::runtime_error
/// with the compiler's output if compilation fails, naming the cache folder if unwritable.
JitResult jit_compile(const std::vector<Function>& functions, const JitOptions& options = {});

}  // namespace stride::codegen
