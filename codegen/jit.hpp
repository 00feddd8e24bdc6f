#pragma once
// The JIT: emit C, compile it with the system C compiler into a shared object, load it.
// Shared objects are cached by a hash of the emitted source and the compiler command, so a
// graph compiled once is loaded, not recompiled, by later runs.
//
// A compile says what it does: before it, "stride: JIT: compiling F functions (first, …; L lines
// of C[ in U units, P at once]) with CC -O2 -march=native into DIR (cached for later runs)", after
// it "stride: JIT: compiled LIB in S s" — on standard error, or wherever set_jit_messages sends
// them. The compiler runs without a shell (platform/process.hpp). jit_compile runs in a
// platform::CompileScope, so that solvers leave its time out of their timings
// (platform/stopwatch.hpp).
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <stride/codegen/compiled_function.hpp>
#include <stride/codegen/function.hpp>

namespace stride::codegen {

struct JitOptions {
  /// C compiler: a program and optional leading arguments separated by spaces (no shell
  /// quoting, e.g. "ccache gcc"); empty: $STRIDE_JIT_CC (likewise), else the compiler stride was
  /// configured with (one path, spaces and all).
  std::string compiler;
  std::string flags = "-O2";  // compiler arguments separated by spaces
  /// Adds -march=native: the code runs where it is compiled, so it may use all of this CPU's
  /// instructions (AVX2, AVX-512 …). The cache key then also holds the CPU's model and flags,
  /// so that a cache folder shared between machines never hands one CPU another's code.
  bool native = true;
  /// Bodies longer than 4000 statements are split into parts, spread over up to 8 more
  /// translation units (the same on every machine) that are compiled this many at a time, then
  /// linked; 0: one per hardware thread.
  int parallel = 0;
  /// Cache folder; empty: $STRIDE_JIT_CACHE, else $XDG_CACHE_HOME/stride/jit, else
  /// ~/.cache/stride/jit.
  std::filesystem::path cache_dir;
};

struct JitResult {
  std::vector<CompiledFunction> functions;  // in the order given
  std::filesystem::path library;            // the shared object
  bool from_cache = false;                  // loaded without compiling
  double compile_ms = 0.0;                  // wall time of the compiler (0 from the cache)
};

/// Compiles `functions` (distinct names) into one shared object. Throws std::runtime_error
/// with the compiler's output if compilation fails, naming the cache folder if unwritable.
JitResult jit_compile(const std::vector<Function>& functions, const JitOptions& options = {});

/// Where the JIT's progress messages go (one line each, without newline); an empty function
/// silences them. Default: standard error. Process-wide; set it before compiling.
void set_jit_messages(std::function<void(std::string_view line)> sink);

}  // namespace stride::codegen
